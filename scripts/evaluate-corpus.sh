#!/usr/bin/env bash
# The denoising accuracy table of issues #5/#6 on a noisy corpus written by
# scripts/make-noisy-corpus.sh:
#
#   scripts/evaluate-corpus.sh MODEL_DIR NOISY_ROOT OUT_DIR [MDVAE_BINARY] [MODES]
#
# For each protocol (joints-gaussian, estimator): the Gaussian smoother's width is tuned on
# NOISY_ROOT/<protocol>/val (lowest mean MPJPE), then the noisy input, the tuned smoother and
# every denoise mode in MODES (default "regression"; e.g. "regression optimize") are scored on
# NOISY_ROOT/<protocol>/test. Reports: OUT_DIR/<protocol>/<row>.{csv,md}, and
# OUT_DIR/summary.md, one line per protocol and method (means over the test files).
# Extra denoise flags: $DENOISE_FLAGS (e.g. "--opt_iterations 20"); $TEST_LIMIT > 0 keeps
# only the first N test files (optimisation is slow on 2 cores).
set -euo pipefail
model=${1:?usage: evaluate-corpus.sh MODEL_DIR NOISY_ROOT OUT_DIR [MDVAE] [MODES]}
noisy=${2:?usage}
out=${3:?usage}
mdvae=${4:-./build/mdvae}
modes=${5:-regression}
sigmas=${SMOOTH_SIGMAS:-"1 1.5 2 3 4 6"}
limit=${TEST_LIMIT:-0}
mkdir -p "$out"

# mean_of CSV COLUMN: the column of the "mean" row that is not the ground truth's.
mean_of() {
  awk -F, -v col="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
    $1 == "mean" && $2 != "ground truth" && $2 != "noisy input" { print $c; exit }' "$1.csv"
}
row_of() {  # CSV LABEL: mpjpe accel_err of that mean row
  awk -F, -v label="$2" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "mpjpe_mm") m = i; if ($i == "accel_err_m_s2") a = i }; next }
    $1 == "mean" && $2 == label { printf "%.1f | %.2f", $m, $a; exit }' "$1.csv"
}

summary="$out/summary.md"
{
  echo "| protocol | method | MPJPE (mm) | accel err (m/s^2) |"
  echo "|---|---|---|---|"
} > "$summary.tmp"
for p in joints-gaussian estimator; do
  dir="$out/$p"
  mkdir -p "$dir"
  test_in="$noisy/$p/test"
  if (( limit > 0 )); then
    test_in="$dir/test_subset"
    mkdir -p "$test_in"
    for f in $(ls "$noisy/$p/test"/*.npz | head -n "$limit"); do ln -sf "$(realpath "$f")" "$test_in/"; done
  fi
  best_sigma="" best=""
  for s in $sigmas; do
    rm -rf "$dir/val_smooth_$s"
    "$mdvae" smooth "$noisy/$p/val" -o "$dir/val_smooth_$s" --smooth_sigma_frames "$s" > /dev/null
    "$mdvae" evaluate --gt "$noisy/$p/val" --pred "$dir/val_smooth_$s" -o "$dir/val_smooth_$s" > /dev/null
    m=$(mean_of "$dir/val_smooth_$s" mpjpe_mm)
    echo "evaluate-corpus: $p smoother sigma $s frames: val MPJPE $m mm"
    if [[ -z "$best" ]] || awk -v a="$m" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$m; best_sigma=$s; fi
  done
  rm -rf "$dir/smoother"
  "$mdvae" smooth "$test_in" -o "$dir/smoother" --smooth_sigma_frames "$best_sigma" > /dev/null
  "$mdvae" evaluate --gt "$test_in" --pred "$dir/smoother" -o "$dir/smoother" > /dev/null
  echo "| $p | noisy input | $(row_of "$dir/smoother" "noisy input") |" >> "$summary.tmp"
  echo "| $p | Gaussian smoother (sigma $best_sigma frames, tuned on val) | $(row_of "$dir/smoother" "fused joints") |" >> "$summary.tmp"
  for mode in $modes; do
    rm -rf "$dir/$mode"
    start=$(date +%s.%N)
    # shellcheck disable=SC2086
    "$mdvae" denoise --model "$model" --mode "$mode" "$test_in" -o "$dir/$mode" ${DENOISE_FLAGS:-} > "$dir/$mode.log"
    secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
    "$mdvae" evaluate --gt "$test_in" --pred "$dir/$mode" -o "$dir/$mode" > /dev/null
    echo "| $p | $mode, fused joints (${secs} s wall) | $(row_of "$dir/$mode" "fused joints") |" >> "$summary.tmp"
    echo "| $p | $mode, decoded params | $(row_of "$dir/$mode" "decoded params") |" >> "$summary.tmp"
  done
done
mv "$summary.tmp" "$summary"
cat "$summary"
