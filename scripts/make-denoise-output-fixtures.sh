#!/usr/bin/env bash
# Records what `mdvae denoise` gives on the committed samples (data/samples/*.npz) with the
# committed model (data/models/default) in each mode, for tests/denoise/denoise_outputs_test.cc:
# the test runs the library's Denoise() with the same settings and compares. The budgets are
# small so that the test stays quick; one thread so that the sums run in one order.
# Usage: scripts/make-denoise-output-fixtures.sh [MDVAE_BINARY]   (default build/mdvae)
set -euo pipefail
cd "$(dirname "$0")/.."
MDVAE=${1:-build/mdvae}
OUT=tests/fixtures/denoise_outputs
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
for sample in data/samples/*.npz; do
  name=$(basename "$sample" .npz)
  for mode in regression optimize finetune-clip; do
    "$MDVAE" denoise --model data/models/default --mode "$mode" --threads 1 --regression_workers 1 \
      --opt_iterations 5 --finetune_clip_iterations 3 --seed 0 "$sample" -o "$TMP/$name.$mode.npz" >/dev/null
    # Only the arrays the test compares, as float32 (the comparison's tolerance is far above
    # float32's rounding), deflated.
    python3 scripts/npz_subset_float32.py "$TMP/$name.$mode.npz" "$OUT/$name.$mode.npz" \
      joints decoded_joints noise_variance decoded_trans
  done
done
