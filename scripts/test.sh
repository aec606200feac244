#!/usr/bin/env bash
# Installs what is missing, builds (Release) and runs every test through ctest.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2
