#!/usr/bin/env bash
# ctest view.chromium: writes viewer pages with `mdvae view` from the shipped sample and a
# denoise output fixture, then checks them in headless chromium (view_chromium_test.mjs).
#   run_view_test.sh MDVAE_BINARY WORK_DIR
# playwright-core (package-lock.json) is installed with `npm ci` into WORK_DIR, once per lock.
# Exits 77 (ctest: skipped) when chromium or node >= 20 is missing; scripts/install-deps.sh
# installs chromium.
set -euo pipefail
cd "$(dirname "$0")/../.."
MDVAE=$1
WORK=$2
CHROMIUM=${MDVAE_CHROMIUM:-/usr/bin/chromium}
if [ ! -x "$CHROMIUM" ]; then
  echo "view.chromium: $CHROMIUM not found (scripts/install-deps.sh installs chromium); skipped"
  exit 77
fi
if ! command -v node > /dev/null || ! command -v npm > /dev/null ||
   [ "$(node -p 'process.versions.node.split(".")[0]')" -lt 20 ]; then
  echo "view.chromium: node >= 20 and npm are needed (playwright-core); skipped"
  exit 77
fi
mkdir -p "$WORK"
lock_sum=$(sha256sum tests/web/package-lock.json | cut -d' ' -f1)
if [ "$(cat "$WORK/npm-ci.done" 2>/dev/null)" != "$lock_sum" ]; then
  cp tests/web/package.json tests/web/package-lock.json "$WORK/"
  (cd "$WORK" && npm ci --no-audit --no-fund --ignore-scripts > npm-ci.log 2>&1) ||
    { cat "$WORK/npm-ci.log"; exit 1; }
  echo "$lock_sum" > "$WORK/npm-ci.done"
fi
sample=data/samples/dataset-1_bye_active_001_estimator.npz
output=tests/fixtures/denoise_outputs/dataset-1_bye_active_001_estimator.regression.npz
"$MDVAE" view "$sample" "$output" --view_labels noisy,regression -o "$WORK/view.html"
"$MDVAE" view "$sample" --view_labels noisy --view_mesh -o "$WORK/mesh.html"
gaussian=data/samples/dataset-1_bye_active_001_joints-gaussian.npz
"$MDVAE" view --view_clips "$sample,$output" "$gaussian" -o "$WORK/clips.html"
MDVAE_CHROMIUM="$CHROMIUM" node tests/web/view_chromium_test.mjs "$WORK" "$WORK/view.html" "$WORK/mesh.html" \
  "$WORK/clips.html" "$WORK/viewer.png"
