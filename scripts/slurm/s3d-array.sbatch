#!/usr/bin/env bash
# One chunk of an s3d conversion per Slurm array task (docs/farm.md):
#
#   sbatch --array=1-8 scripts/slurm/s3d-array.sbatch [--chunks N] [--log-dir DIR] [--s3d PATH] \
#     -- convert --color 'shot/a.####.exr' --frames 1001-1480 -o 'out/%V.####.exr'
#
# Task I of the array runs `s3d <args> --chunk I/N --resume --quiet --summary DIR/chunk-I.json`,
# so a requeued task skips the frames it already wrote and finishes its chunk. N is the array's
# task count, which is only right for --array=1-N; rerunning some chunks (--array=3,7) needs
# --chunks N. The task exits with s3d's code. The job runs in the submit folder.
#SBATCH --job-name=s3d
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail

# Mistakes in the submission exit 64 (EX_USAGE), apart from s3d's 0 (done), 1 (stopped by an
# error), 2 (some frames failed) and 143 (SIGTERM, which Slurm sends before it kills a preempted
# or requeued task: the frames in flight were finished, no temporary is left).
fail() {
  echo "s3d-array: $*" >&2
  exit 64
}

chunks=""
log_dir=""
s3d=s3d
while [ $# -gt 0 ]; do
  case "$1" in
    --chunks) [ $# -ge 2 ] || fail "--chunks needs a value"; chunks=$2; shift 2 ;;
    --chunks=*) chunks=${1#*=}; shift ;;
    --log-dir) [ $# -ge 2 ] || fail "--log-dir needs a value"; log_dir=$2; shift 2 ;;
    --log-dir=*) log_dir=${1#*=}; shift ;;
    --s3d) [ $# -ge 2 ] || fail "--s3d needs a value"; s3d=$2; shift 2 ;;
    --s3d=*) s3d=${1#*=}; shift ;;
    --) shift; break ;;
    *) break ;;  # the s3d arguments, without a separating --
  esac
done
[ $# -gt 0 ] || fail "no s3d arguments; usage: sbatch --array=1-N s3d-array.sbatch [--chunks N] -- convert ..."

[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || fail "not an array task: submit with sbatch --array=1-N"
task=$SLURM_ARRAY_TASK_ID
if [ -z "$chunks" ]; then
  # Only an array 1-N tells N by itself: 1-8:2 or 3,7 would silently give other chunk bounds.
  # shellcheck disable=SC2153 # Slurm sets SLURM_ARRAY_TASK_MIN/MAX/COUNT for array tasks.
  if [ "$SLURM_ARRAY_TASK_MIN" != 1 ] || [ "$SLURM_ARRAY_TASK_MAX" != "$SLURM_ARRAY_TASK_COUNT" ]; then
    fail "array ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX} of $SLURM_ARRAY_TASK_COUNT tasks" \
      "is not 1-N: give the chunk count with --chunks N"
  fi
  chunks=$SLURM_ARRAY_TASK_COUNT
fi
[[ "$chunks" =~ ^[1-9][0-9]*$ ]] || fail "--chunks '$chunks' is not a positive integer"
if [ "$task" -lt 1 ] || [ "$task" -gt "$chunks" ]; then
  fail "array task $task is outside chunks 1-$chunks"
fi

command -v "$s3d" >/dev/null || fail "s3d binary '$s3d' not found (give --s3d PATH)"
# The job runs in the submit folder, so relative paths mean what they meant at sbatch time.
log_dir=${log_dir:-s3d-logs/$SLURM_ARRAY_JOB_ID}
mkdir -p "$log_dir"

args=("$@")
# s3d uses every core of the machine by default; on a farm node it gets only its allocation.
threads_given=0
for a in "${args[@]}"; do
  case "$a" in
    --threads | --threads=*) threads_given=1 ;;
    --chunk | --chunk=* | --summary | --summary=*) fail "give no ${a%%=*}: the script sets it per task" ;;
  esac
done
if [ "$threads_given" = 0 ] && [ -n "${SLURM_CPUS_ON_NODE:-}" ]; then
  args+=(--threads "$SLURM_CPUS_ON_NODE")
fi
args+=(--chunk "$task/$chunks" --resume --quiet --summary "$log_dir/chunk-$task.json")

echo "s3d-array: job ${SLURM_ARRAY_JOB_ID}_$task, chunk $task/$chunks," \
  "attempt $((${SLURM_RESTART_COUNT:-0} + 1)), on $(hostname -s) at $(date '+%F %T')"
echo "s3d-array: $(printf '%q ' "$s3d" "${args[@]}")"
exec "$s3d" "${args[@]}"
