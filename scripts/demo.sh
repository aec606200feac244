#!/usr/bin/env bash
# The main job on the bundled clip: render clips/track.json (center view with an overscan
# margin, plus the true eyes), convert the center sequence into both eyes with diagnostics
# and statistics, and inspect one frame.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/deps.sh
bash scripts/build.sh s3d

s3d=build/cli/s3d
out=out/demo
rm -rf "$out"  # a fresh run: nothing left over from an earlier build

"$s3d" render clips/track.json -o "$out/render" --truth --overscan 32 --quiet
"$s3d" convert --color "$out/render/center.####.exr" --frames 0-47 --layout separate \
  -o "$out/eyes/%V.####.exr" --diagnostics "$out/diagnostics" --stats "$out/stats.json" \
  --summary "$out/summary.json"
"$s3d" inspect --color "$out/render/center.0024.exr" -o "$out/inspect"

cat <<MSG

Demo outputs (under $out/):
  render/center.####.exr         the rendered clip, 48 frames (color + Z + id, rig in the header)
  render/display.####.png        the center view tone-mapped for display
  render/left.####.exr, right.*  true two-eye renders of the same frames (scene-referred)
  render/left.####.png, right.*  the true eyes through the post chain, for display
  eyes/left.####.exr, right.*    the eyes s3d synthesized from the center view
  diagnostics/                   hole classes, parallax, clamps, previews per frame
  stats.json, summary.json       per-frame statistics and the run summary
  inspect/                       inspection of frame 24
MSG
