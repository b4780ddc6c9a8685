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
TEST_NAME=view.chromium
# shellcheck source=tests/web/browser_test_setup.sh
source tests/web/browser_test_setup.sh
sample=data/samples/dataset-1_bye_active_001_estimator.npz
output=tests/fixtures/denoise_outputs/dataset-1_bye_active_001_estimator.regression.npz
"$MDVAE" view "$sample" "$output" --view_labels noisy,regression -o "$WORK/view.html"
"$MDVAE" view "$sample" --view_labels noisy --view_mesh -o "$WORK/mesh.html"
gaussian=data/samples/dataset-1_bye_active_001_joints-gaussian.npz
"$MDVAE" view --view_clips "$sample,$output" "$gaussian" -o "$WORK/clips.html"
MDVAE_CHROMIUM="$CHROMIUM" node tests/web/view_chromium_test.mjs "$WORK" "$WORK/view.html" "$WORK/mesh.html" \
  "$WORK/clips.html" "$WORK/viewer.png"
