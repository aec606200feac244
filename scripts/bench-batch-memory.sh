#!/usr/bin/env bash
# Peak memory of a long batch conversion: the 1080p sample frame as an N-frame EXR
# sequence (hard links: no disk cost) converted to stereo EXR, with the default thread count
# and with --threads 1. Prints the peak resident set (VmHWM, from --summary) and the stage
# times. Usage: scripts/bench-batch-memory.sh [FRAMES=500]   (after scripts/build.sh s3d)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
frames=${1:-500}
s3d=build/cli/s3d
work=$(mktemp -d /tmp/s3d-memory.XXXXXX)
trap 'rm -rf "$work"' EXIT

"$s3d" sample --width 1920 --height 1080 --samples 1 -o "$work/one" >/dev/null
mkdir -p "$work/in"
for i in $(seq 1 "$frames"); do ln "$work/one/center.exr" "$(printf '%s/in/center.%04d.exr' "$work" "$i")"; done

for threads in default 1; do
  extra=()
  [ "$threads" = default ] || extra=(--threads "$threads")
  "$s3d" convert --color "$work/in/center.####.exr" --frames "1-$frames" --layout stereo-exr \
    -o "$work/out/stereo.####.exr" --quiet --summary "$work/summary.json" "${extra[@]}"
  python3 - "$work/summary.json" "$threads" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
st = s["stages_ms"]
print(f"threads {sys.argv[2]} ({s['threads']}), {s['frames']['done']} frames, max in flight {s['max_in_flight']}: "
      f"peak RSS {s['peak_rss_mb']:.0f} MiB, {s['fps']:.2f} fps; per frame read {st['read']['per_frame']:.0f} ms, "
      f"convert {st['convert']['per_frame']:.0f} ms, write {st['write']['per_frame']:.0f} ms")
PY
  rm -rf "$work/out"
done
