#!/usr/bin/env bash
# Regenerates the pictures in docs/img/ shown by README.md and docs/export.md, as a user makes them:
# a certified E06 plan of CantiBoxLeft with its timeline chart, the viewer page and the per-beam
# pictures of its export, a headless-Chromium screenshot of the viewer, and the comparison timeline.
#   bash tools/viz_pictures.sh            (needs `make setup` and the Debian package chromium)
#   PLAN=my.E06.json bash tools/viz_pictures.sh   reuses a plan (the plan's timeline chart is then not redrawn)
set -euo pipefail
cd "$(dirname "$0")/.."
RB=${RB:-.venv/bin/robarch}
OUT=${OUT:-out/viz}
BOX=CantiBoxLeft
IMG=docs/img
mkdir -p "$OUT" "$IMG"
if [ -z "${PLAN:-}" ]; then
  PLAN="$OUT/$BOX.E06.json"
  $RB plan fixtures/designs/$BOX.json -e E06 --costs fixtures/durations/$BOX.json --out "$PLAN" \
      --chart "$IMG/${BOX}_timeline.png"
fi
$RB compare fixtures/designs/$BOX.json --plan "$PLAN" --chart "$IMG/${BOX}_compare_timeline.png" --timeline
$RB export "$PLAN" --format html --out "$OUT/html" --render "$OUT/render"
$RB export "$PLAN" --format gltf --out "$OUT/gltf"
cp "$OUT/render/${BOX}_storyboard.png" "$OUT/render/${BOX}_b10.png" "$IMG/"
# the viewer at step 64 (0-based 63: the placement of b10 with its clamps), camera on the structure
chromium --headless --no-sandbox --enable-unsafe-swiftshader --use-angle=swiftshader --hide-scrollbars \
    --window-size=1280,760 --virtual-time-budget=10000 --screenshot="$IMG/viewer.png" \
    "file://$PWD/$OUT/html/$BOX.html#step=63&cam=structure" 2>/dev/null
ls -l "$IMG"
