#!/usr/bin/env bash
# The main job on the bundled input: render the sample frame (center view plus the true eyes),
# convert the center view into both eyes with diagnostics and statistics, and inspect it.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/deps.sh
bash scripts/build.sh s3d

s3d=build/cli/s3d
out=out/demo
rm -rf "$out"  # a fresh run: nothing left over from an earlier build

"$s3d" sample -o "$out/input" --truth
"$s3d" convert --color "$out/input/center.exr" -o "$out/eyes/%V.exr" \
  --diagnostics "$out/diagnostics" --stats "$out/stats.json"
"$s3d" inspect --color "$out/input/center.exr" -o "$out/inspect"

cat <<MSG

Demo outputs (under $out/):
  input/center.exr              the sample frame (color + Z, rig in the header)
  input/left.exr, right.exr     true two-eye renders of the same scene
  eyes/left.exr, eyes/right.exr synthesized eyes
  diagnostics/                  hole classes, parallax, clamps, previews
  stats.json                    per-frame statistics
  inspect/                      per-frame inspection of the center view
MSG
