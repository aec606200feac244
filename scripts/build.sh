#!/usr/bin/env bash
# Configures and builds s3d (Release, Ninja) into build/: every target, or the ones named
# (scripts/demo.sh builds only the s3d executable).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
if [ $# -gt 0 ]; then
  cmake --build build -j"$(nproc)" --target "$@"
else
  cmake --build build -j"$(nproc)"
fi
