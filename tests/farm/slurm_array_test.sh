#!/usr/bin/env bash
# Farm.SlurmArrayEqualsSingleRun: on a real single-node Slurm cluster (tests/farm/slurm_cluster.sh),
# scripts/slurm/s3d-array.sbatch converts a sequence in chunks, one per array task, and
#  1. the array's outputs are the single-process run's, file for file and byte for byte;
#  2. a task stopped mid-chunk and requeued (scontrol requeue: Slurm sends SIGTERM, which s3d
#     ends on after its frames in flight, leaving no temporary, and runs it again) finishes its
#     chunk with --resume: the frames it had written are kept, not rewritten, and the chunk's
#     files are again byte-identical to the single run's.
# Usage: slurm_array_test.sh PATH/TO/s3d. Exit 0 pass, 1 fail, 77 skip. It skips only where Slurm
# cannot run at all: not root, or the packages missing and not installable (SLURM_TEST_INSTALL=0
# forbids installing); tests/expected_skips.txt allows that skip. Where Slurm is installed, daemons
# that do not come up fail the test, with their logs.
set -euo pipefail

if [ $# -ne 1 ] || [ ! -x "$1" ]; then
  echo "usage: $0 PATH/TO/s3d" >&2
  exit 2
fi
s3d=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
sbatch_script=$(realpath "$here/../../scripts/slurm/s3d-array.sbatch")
# shellcheck source=tests/farm/slurm_cluster.sh
source "$here/slurm_cluster.sh"

first_frame=1001
frame_count=16
frames=$first_frame-$((first_frame + frame_count - 1))
array_chunks=4    # part 1: 4 tasks of 4 frames
requeue_chunks=2  # part 2: task 2 of 2, 8 frames
requeue_task=2
t_start=$(date +%s.%N)
t_phase=$t_start

say() { echo "farm-test: $*"; }
fail() {
  echo "farm-test: FAIL: $*" >&2
  exit 1
}
# Prints the time since the previous phase and since the start.
phase_done() {
  local now
  now=$(date +%s.%N)
  say "$(awk -v what="$1" -v now="$now" -v phase="$t_phase" -v start="$t_start" \
    'BEGIN { printf "%-46s %5.1f s (total %5.1f s)", what, now - phase, now - start }')"
  t_phase=$now
}

help=$("$s3d" convert --help)
for flag in --chunk --resume --quiet --summary; do
  grep -qE -- "(^|[ ,])$flag([ ,=]|$)" <<<"$help" || fail "$s3d convert has no $flag option"
done

if ! why=$(slurm_cluster_usable); then
  echo "farm-test: SKIP: Slurm cannot run here: $why"
  exit 77
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/s3d-farm.$$.XXXXXX")
chmod 755 "$work"  # the cluster's munged runs as user munge and must reach its socket in here
on_exit() {
  local rc=$?
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    slurm_cluster_logs >&2 || true
    for f in "$work"/logs/*.out; do
      [ -f "$f" ] && { echo "--- $f" >&2; cat "$f" >&2; }
    done
  fi
  slurm_cluster_stop
  if [ "$rc" -eq 0 ] || [ "$rc" -eq 77 ]; then
    rm -rf "$work"
  else
    echo "farm-test: kept $work" >&2
  fi
}
trap on_exit EXIT
trap 'exit 130' INT TERM
phase_done "checked tools"

# Frames that differ: the sample scene seen with a field of view that widens frame by frame (the
# rig is in each file's header, so convert reprojects each with its own focal length).
mkdir -p "$work/in" "$work/logs"
for ((i = 0; i < frame_count; i++)); do
  "$s3d" sample -o "$work/render" --width 384 --height 216 --samples 1 --fov $((44 + i)) >/dev/null
  mv "$work/render/center.exr" "$work/in/center.$((first_frame + i)).exr"
done
convert_args=(convert --color "$work/in/center.####.exr" --frames "$frames")
phase_done "rendered $frame_count input frames"

"$s3d" "${convert_args[@]}" -o "$work/out-single/%V.####.exr" --quiet
# The reference file list for part 2: the same chunk converted without Slurm.
"$s3d" "${convert_args[@]}" -o "$work/out-chunk/%V.####.exr" \
  --chunk "$requeue_task/$requeue_chunks" --quiet
phase_done "converted in one process (and one chunk)"

if ! slurm_cluster_start "$work/cluster" >"$work/logs/cluster-start.log" 2>&1; then
  cat "$work/logs/cluster-start.log" >&2
  fail "Slurm is installed but its daemons did not come up (their logs follow)"
fi
phase_done "started munged, slurmctld, slurmd"

# Final output names only: a killed writer may leave a hidden temporary file (.left.tmp-…).
list_outputs() { (cd "$1" && find . -maxdepth 1 -type f ! -name '.*' | sort); }

# Every file of folder $1 equals the single run's file of the same name.
same_as_single() {
  local f
  while read -r f; do
    cmp "$work/out-single/$f" "$1/$f" || fail "$1/$f differs from the single run's"
  done < <(list_outputs "$1")
}

# Waits for job $1 to leave the queue, then checks that its tasks $2 (e.g. "1 2 3 4") all
# completed with exit code 0.
expect_completed() {
  local id=$1 want=$2 states got
  slurm_wait_gone "$id" 90 || fail "job $id still queued after 90 s"
  states=$(slurm_task_states "$id") || fail "scontrol cannot show job $id"
  got=$(awk '$2 == "COMPLETED" && $3 == "0:0" { print $1 }' <<<"$states" | xargs)
  [ "$got" = "$want" ] || fail "job $id: want tasks '$want' COMPLETED 0:0, got:"$'\n'"$states"
}

# The integer keys of a --summary file (JSON, one key per line): expect_summary FILE "k=v ...".
expect_summary() {
  [ -s "$1" ] || fail "no summary $1"
  local kv got
  for kv in $2; do
    got=$(grep -oE "\"${kv%%=*}\": [0-9]+" "$1" | head -n 1 | grep -oE '[0-9]+$' || true)
    [ "$got" = "${kv#*=}" ] || fail "$1: want ${kv%%=*} ${kv#*=}, got '$got':"$'\n'"$(cat "$1")"
  done
}

submit() {
  timeout "$SLURM_CLIENT_TIMEOUT" sbatch --parsable --chdir="$work" \
    --output="$work/logs/slurm-%A_%a.out" "$@"
}

# Part 1: one chunk per array task equals the single run.
id=$(submit --array=1-$array_chunks "$sbatch_script" --s3d "$s3d" --log-dir "$work/logs/array" \
  -- "${convert_args[@]}" -o "$work/out-array/%V.####.exr")
expect_completed "$id" "$(seq -s ' ' 1 $array_chunks)"
phase_done "array of $array_chunks tasks ran"
[ "$(list_outputs "$work/out-single")" = "$(list_outputs "$work/out-array")" ] ||
  fail "the array wrote other files than the single run:"$'\n'"$(diff <(list_outputs "$work/out-single") <(list_outputs "$work/out-array"))"
same_as_single "$work/out-array"
# Each task's --summary: its chunk converted, nothing skipped, nothing failed.
per_chunk=$((frame_count / array_chunks))
for ((t = 1; t <= array_chunks; t++)); do
  expect_summary "$work/logs/array/chunk-$t.json" \
    "selected=$per_chunk done=$per_chunk skipped=0 failed=0 exit_code=0"
done
# The completion check docs/farm.md gives: a --resume run over every frame finds nothing to do.
"$s3d" "${convert_args[@]}" -o "$work/out-array/%V.####.exr" --resume --quiet \
  --summary "$work/logs/check.json"
expect_summary "$work/logs/check.json" \
  "selected=$frame_count done=0 skipped=$frame_count failed=0 exit_code=0"
say "part 1: $(list_outputs "$work/out-array" | wc -l) files from $array_chunks tasks equal the single run's"

# Part 2: stop the task once it has written its first frame, requeue it, let it finish.
out=$work/out-requeue
want_files=$(list_outputs "$work/out-chunk")
[ -n "$want_files" ] || fail "s3d convert --chunk $requeue_task/$requeue_chunks wrote nothing"
want_count=$(wc -l <<<"$want_files")
frame_of() { sed -E 's/.*\.([0-9]+)\.[^.]+$/\1/'; }  # ./left.1009.exr -> 1009
files_per_frame=$((want_count / $(frame_of <<<"$want_files" | sort -u | wc -l)))
id=$(submit --array=$requeue_task "$sbatch_script" --chunks $requeue_chunks --s3d "$s3d" \
  --log-dir "$work/logs/requeue" -- "${convert_args[@]}" -o "$out/%V.####.exr")

# The task's s3d process, or nothing yet. Slurm lists a step's pids (PID JOBID STEPID ...), and
# lists -1 while a step starts: only a pid whose executable is our s3d and whose command line
# names this task's summary file is taken, so nothing but that process is ever signalled.
s3d_pid() {
  local job candidate
  job=$(timeout "$SLURM_CLIENT_TIMEOUT" squeue -h -j "$1" -o %A 2>/dev/null) || return 0
  [[ "$job" =~ ^[0-9]+$ ]] || return 0
  for candidate in $(timeout "$SLURM_CLIENT_TIMEOUT" scontrol listpids "$job" 2>/dev/null |
    awk '$2 == "'"$job"'" { print $1 }'); do
    [[ "$candidate" =~ ^[1-9][0-9]*$ ]] || continue
    [ "$(readlink "/proc/$candidate/exe" 2>/dev/null)" = "$s3d" ] || continue
    tr '\0' ' ' <"/proc/$candidate/cmdline" 2>/dev/null | grep -qF -- "$2" || continue
    echo "$candidate"
    return 0
  done
}
# The frames of $out whose every file exists (a frame is the unit --resume skips).
whole_frames() {
  [ -d "$out" ] || return 0
  list_outputs "$out" | frame_of | sort | uniq -c |
    awk -v n="$files_per_frame" '$1 == n { print $2 }' | xargs
}
deadline=$((SECONDS + 30))
pid=""
until [ -n "$pid" ]; do
  [ "$SECONDS" -lt "$deadline" ] || fail "task $requeue_task's s3d did not start within 30 s"
  pid=$(s3d_pid "${id}_$requeue_task" "$work/logs/requeue/chunk-$requeue_task.json")
  [ -n "$pid" ] || sleep 0.05
done
kill -STOP "$pid"
# Then let it run in 10 ms slices until it has finished a whole frame: the stop falls early in
# the chunk however fast or loaded the machine is.
until [ -n "$(whole_frames)" ]; do
  [ "$SECONDS" -lt "$deadline" ] || fail "task $requeue_task wrote no whole frame within 30 s"
  kill -CONT "$pid" 2>/dev/null || fail "s3d (pid $pid) ended before it could be stopped"
  sleep 0.01
  kill -STOP "$pid"
done
done_at_stop=$(list_outputs "$out" | wc -l)
say "stopped s3d (pid $pid) after $done_at_stop of $want_count files"
[ "$done_at_stop" -lt "$want_count" ] ||
  fail "the chunk was complete before it could be stopped: nothing was left to resume"
timeout "$SLURM_CLIENT_TIMEOUT" scontrol requeue "${id}_$requeue_task"
deadline=$((SECONDS + 20))
while kill -0 "$pid" 2>/dev/null; do
  [ "$SECONDS" -lt "$deadline" ] || fail "s3d (pid $pid) still runs 20 s after the requeue"
  sleep 0.1
done
# What the first attempt finished; the glob leaves out hidden temporary files.
kept_frames=$(whole_frames)
before=$(cd "$out" && for frame in $kept_frames; do stat -c '%n %i %Y' ./*."$frame".*; done)
phase_done "task stopped mid-chunk, requeued"

expect_completed "$id" "$requeue_task"
phase_done "requeued task finished"
restarts=$(timeout "$SLURM_CLIENT_TIMEOUT" scontrol -o show job "$id" | grep -o 'Restarts=[0-9]*')
[ "$restarts" = Restarts=1 ] || fail "task $requeue_task: want Restarts=1, got '$restarts'"
kept_count=$(wc -w <<<"$kept_frames")
chunk_frames=$((want_count / files_per_frame))
expect_summary "$work/logs/requeue/chunk-$requeue_task.json" \
  "selected=$chunk_frames done=$((chunk_frames - kept_count)) skipped=$kept_count failed=0 exit_code=0"
[ "$(list_outputs "$out")" = "$want_files" ] ||
  fail "the requeued task wrote other files than its chunk:"$'\n'"$(diff <(echo "$want_files") <(list_outputs "$out"))"
same_as_single "$out"
# --resume kept the frames the first attempt had finished: same inode, same time.
while read -r name inode mtime; do
  now=$(stat -c '%i %Y' "$out/$name")
  [ "$now" = "$inode $mtime" ] || fail "$name was rewritten after the requeue (--resume redid it)"
done <<<"$before"
# The requeue sent SIGTERM before SIGKILL: the first attempt finished its frames in flight and
# ended by itself, leaving no temporary.
grep -qF "s3d: interrupted by SIGTERM after" "$work"/logs/slurm-"${id}"_"$requeue_task".out ||
  fail "the first attempt did not end on SIGTERM:"$'\n'"$(cat "$work"/logs/slurm-"${id}"_"$requeue_task".out)"
leftovers=$(find "$out" -maxdepth 1 -name '.*' -type f -printf '%f ')
[ -z "$leftovers" ] || fail "the attempt ended by SIGTERM left temporary files: $leftovers"
say "part 2: the requeued task kept frames $kept_frames and wrote the rest; $want_count files equal the single run's"

phase_done "checked outputs"
say "PASS"
