#!/usr/bin/env bash
# Installs what the clang sanitizer + libFuzzer build needs (scripts/test-sanitizers.sh,
# scripts/fuzz.sh), only what is missing: clang 14 and its compiler-rt (libclang_rt.fuzzer,
# the ASan/UBSan runtimes, FuzzedDataProvider.h).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
DEPS_NAME=deps-fuzz bash scripts/deps.sh clang libclang-rt-14-dev
