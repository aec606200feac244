#!/usr/bin/env bash
# Runs each libFuzzer target of fuzz/ for a bounded time (FUZZ_SECONDS each, default 60), one
# after the other (two cores), on a scratch copy of its corpus in build-asan/fuzz-work/ (the
# repository's corpus stays as it is; copy an input from there into fuzz/corpus/<target>/ to
# keep it). Any crash, sanitizer finding, failed check, timeout or leak fails the run; the input
# is saved as build-asan/fuzz-work/<target>-crash-* (or -timeout-, -leak-) and printed.
# Needs scripts/test-sanitizers.sh's build first (it builds the targets).
# Usage: scripts/fuzz.sh [target ...]   (default: all: clip_parser depth_decode reproject reproject_runs)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)
build=build-asan
seconds=${FUZZ_SECONDS:-60}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(clip_parser depth_decode reproject reproject_runs)

# Reports go to stderr here (libFuzzer saves the input); the same suppressions as the tests.
export ASAN_OPTIONS="detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$root/scripts/ubsan.supp"

work=$root/$build/fuzz-work
status=0
for t in "${targets[@]}"; do
  exe=$root/$build/fuzz/fuzz_$t
  [ -x "$exe" ] || { echo "fuzz: $exe missing: run scripts/test-sanitizers.sh first" >&2; exit 1; }
  rm -rf "$work/$t" "$work/$t"-*
  mkdir -p "$work/$t"
  cp -r "fuzz/corpus/$t/." "$work/$t/"
  dict=()
  [ -f "fuzz/$t.dict" ] && dict=(-dict="fuzz/$t.dict")
  echo "fuzz: $t for ${seconds}s"
  rc=0
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/$t-" "${dict[@]}" "$work/$t" >"$work/$t.log" 2>&1 || rc=$?
  grep -E '^(stat::number_of_executed_units|stat::new_units_added)' "$work/$t.log" | sed "s/^/fuzz: $t: /" || true
  if [ $rc -ne 0 ]; then
    echo "fuzz: $t FAILED (exit $rc); last lines of $work/$t.log:" >&2
    tail -n 60 "$work/$t.log" >&2
    for f in "$work/$t"-*; do
      [ -f "$f" ] && { echo "fuzz: input $f (base64):" >&2; base64 "$f" | head -c 4000 >&2; echo >&2; }
    done
    status=1
  fi
done
[ $status -eq 0 ] && echo "fuzz: ${#targets[@]} targets ran ${seconds}s each without a finding"
exit $status
