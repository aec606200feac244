#!/usr/bin/env bash
# s3d's video throughput against the ffmpeg command line, in the same run, alternately.
# Fixture (made here with ffmpeg): 1920x1080 H.264 colour with an AAC track plus an 8-bit depth
# video, FRAMES frames at 25 fps. A: s3d converts it to half side-by-side H.264 with the audio
# copied; B: ffmpeg transcodes the colour stream to the same size, codec, CRF and preset with
# the audio copied. Each pair prints both frame rates and A/B; the median ratio closes.
# Then peak memory for a third and for all of the clip (flat: the same within noise).
# Usage: scripts/bench-video.sh [REPETITIONS (5)] [FRAMES (300)]   (S3D=path/to/s3d)
set -euo pipefail
reps=${1:-5}
frames=${2:-300}
here=$(cd "$(dirname "$0")/.." && pwd)
s3d=${S3D:-$here/build/cli/s3d}
crf=${CRF:-23}
preset=${PRESET:-medium}
work=$(mktemp -d /tmp/s3d-bench-video.XXXXXX)
trap 'rm -rf "$work"' EXIT
bash "$here/scripts/deps.sh" ffmpeg time >/dev/null

seconds=$(awk -v f="$frames" 'BEGIN { printf "%.3f", f / 25 }')
ffmpeg -v error -y -f lavfi -i "testsrc2=size=1920x1080:rate=25:duration=$seconds" \
  -f lavfi -i "sine=frequency=440:duration=$seconds" -c:v libx264 -preset fast -crf 18 \
  -pix_fmt yuv420p -c:a aac "$work/color.mp4"
ffmpeg -v error -y -f lavfi -i "testsrc2=size=1920x1080:rate=25:duration=$seconds" \
  -vf "format=gray,boxblur=8" -c:v libx264 -preset fast -crf 18 "$work/depth.mp4"

rig=(--depth-kind inverse --near 1 --far 100 --fov 60 --interaxial 0.1 --convergence 8)
run_s3d() {  # $1: frames flag or empty; prints "wall_s peak_kb"
  /usr/bin/time -f "%e %M" -o "$work/t" "$s3d" convert -q --color "$work/color.mp4" \
    --depth "$work/depth.mp4" "${rig[@]}" ${1:+--frames "$1"} --layout sbs-half \
    --codec libx264 --crf "$crf" --preset "$preset" -o "$work/s3d.mp4"
  cat "$work/t"
}
run_ffmpeg() {
  /usr/bin/time -f "%e %M" -o "$work/t" ffmpeg -v error -y -i "$work/color.mp4" \
    -c:v libx264 -crf "$crf" -preset "$preset" -c:a copy "$work/ffmpeg.mp4"
  cat "$work/t"
}

echo "pair  s3d_fps  ffmpeg_fps  ratio"
ratios=()
for k in $(seq 1 "$reps"); do
  read -r a _ < <(run_s3d "")
  read -r b _ < <(run_ffmpeg)
  r=$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.3f", b / a }')
  ratios+=("$r")
  awk -v k="$k" -v a="$a" -v b="$b" -v n="$frames" -v r="$r" \
    'BEGIN { printf "%4d  %7.2f  %10.2f  %5s\n", k, n / a, n / b, r }'
done
printf '%s\n' "${ratios[@]}" | sort -n | awk '{ v[NR] = $1 } END { printf "median s3d/ffmpeg fps ratio: %s (%d pairs)\n", v[int((NR + 1) / 2)], NR }'
read -r _ third < <(run_s3d "0-$((frames / 3 - 1))")
read -r _ whole < <(run_s3d "")
echo "peak RSS: $((third / 1024)) MiB for $((frames / 3)) frames, $((whole / 1024)) MiB for $frames"
