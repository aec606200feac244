#!/usr/bin/env bash
# Fails when ctest skipped a test that tests/expected_skips.txt does not allow, and prints every
# skipped test with its reason: the list's, and the test's own message. Reads the JUnit file of
# `ctest --output-junit FILE` (scripts/test.sh and scripts/test-sanitizers.sh pass one). A test is
# skipped when GTEST_SKIP ran (gtest_discover_tests gives each test the regular expression of
# gtest's "[  SKIPPED ]" line), when it exited with its SKIP_RETURN_CODE (the farm test's 77), or
# when it is disabled (DISABLED_ in gtest).
# Usage: scripts/check-skips.sh JUNIT_FILE [EXPECTED_SKIPS_FILE]
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
junit=${1:?usage: check-skips.sh JUNIT_FILE [EXPECTED_SKIPS_FILE]}
list=${2:-$root/tests/expected_skips.txt}
[ -s "$junit" ] || { echo "check-skips: no ctest JUnit output at $junit" >&2; exit 1; }
[ -f "$list" ] || { echo "check-skips: no list of expected skips at $list" >&2; exit 1; }

# The list: "PATTERN REASON" per line (a ctest test name or a shell glob over it), # comments.
patterns=()
reasons=()
while read -r pattern reason; do
  if [ -z "$pattern" ] || [ "${pattern:0:1}" = "#" ]; then continue; fi
  if [ -z "$reason" ]; then
    echo "check-skips: $list: '$pattern' has no reason" >&2
    exit 1
  fi
  patterns+=("$pattern")
  reasons+=("$reason")
done <"$list"

# One line per skipped test: NAME<TAB>MESSAGE. ctest writes each <testcase ...> on one
# line and the test's output in <system-out>; gtest's skip message is the text between
# "FILE:LINE: Skipped" and "[  SKIPPED ]", another test's is its lines that say SKIP.
skipped=$(awk '
  function unescape(s) {
    gsub(/&lt;/, "<", s); gsub(/&gt;/, ">", s); gsub(/&quot;/, "\"", s); gsub(/&apos;/, "'\''", s)
    gsub(/&amp;/, "\\&", s)
    return s
  }
  function flush() {
    if (name != "") print name "\t" (gtest != "" ? gtest : other != "" ? other : "(no message; ctest: " how ")")
    name = ""
  }
  /<testcase / {
    flush()
    if (match($0, /status="(notrun|disabled)"/)) {
      how = substr($0, RSTART + 8, RLENGTH - 9)
      match($0, /name="[^"]*"/)
      name = unescape(substr($0, RSTART + 6, RLENGTH - 7))
      gtest = ""; other = ""; in_gtest = 0
    }
    next
  }
  name == "" { next }
  /<skipped message="/ { match($0, /message="[^"]*"/); how = unescape(substr($0, RSTART + 9, RLENGTH - 10)); next }
  /^\[  SKIPPED \]/ { in_gtest = 0; next }
  in_gtest { gtest = gtest (gtest == "" ? "" : " ") unescape($0); next }
  /: Skipped$/ { in_gtest = 1; next }
  /SKIP/ { line = unescape($0); sub(/^.*<system-out>/, "", line); other = other (other == "" ? "" : " ") line }
  /<\/testcase>/ { flush() }
  END { flush() }
' "$junit")

unexpected=0
count=0
while IFS=$'\t' read -r name message; do
  [ -n "$name" ] || continue
  count=$((count + 1))
  reason=""
  for i in "${!patterns[@]}"; do
    # shellcheck disable=SC2053  # the pattern is a glob on purpose
    if [[ $name == ${patterns[i]} ]]; then
      reason=${reasons[i]}
      break
    fi
  done
  if [ -n "$reason" ]; then
    echo "check-skips: skipped (expected: $reason): $name: $message"
  else
    echo "check-skips: SKIPPED, NOT ON THE LIST ($list): $name: $message" >&2
    unexpected=$((unexpected + 1))
  fi
done <<<"$skipped"

if [ "$unexpected" -gt 0 ]; then
  echo "check-skips: FAIL: $unexpected of $count skipped tests are not on $list (make them run, or add each with its reason)" >&2
  exit 1
fi
echo "check-skips: $count skipped tests, all on the list"
