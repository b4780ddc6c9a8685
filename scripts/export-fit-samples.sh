#!/usr/bin/env bash
# The export fit measured on the committed samples (docs/results/2026-12-17_export_fit_samples.md):
#
#   scripts/export-fit-samples.sh OUT_DIR [MDVAE_BINARY]
#
# For each sample and mode (regression; optimize with 10 iterations), with the export fit on
# and off: `denoise --bvh`, `evaluate` of the output (exported motion, fused joints, decoded
# params, noisy input, exported vs fused joints), then the BVH re-imported with `import-bvh`
# and evaluated (what a user who opens the BVH gets). OUT_DIR/summary.md has one line each.
set -euo pipefail
out=${1:?usage: export-fit-samples.sh OUT_DIR [MDVAE_BINARY]}
mdvae=${2:-./build/mdvae}
mkdir -p "$out"
row() {  # CSV LABEL -> "mpjpe | v2v | accel err | skate"
  awk -F, -v label="$2" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "mpjpe_mm") m = i; if ($i == "v2v_mm") v = i;
      if ($i == "accel_err_m_s2") a = i; if ($i == "skate_m_s") k = i }; next }
    $2 == label { printf "%.1f | %s | %.2f | %s", $m, ($v == "" ? "n/a" : sprintf("%.1f", $v)), $a,
      ($k == "" ? "n/a" : sprintf("%.3f", $k)); exit }' "$1.csv"
}
summary="$out/summary.md"
{
  echo "| sample | mode | export fit | row | MPJPE (mm) | V2V (mm) | accel err (m/s^2) | skate (m/s) |"
  echo "|---|---|---|---|---|---|---|---|"
} > "$summary.tmp"
for sample in data/samples/*.npz; do
  name=$(basename "$sample" .npz)
  for mode in regression optimize; do
    flags=()
    [[ $mode == optimize ]] && flags=(--opt_iterations 10)
    for fit in true false; do
      tag="$out/$name.$mode.fit-$fit"
      rm -f "$tag".npz "$tag".bvh "$tag".reimported.npz
      "$mdvae" denoise --model data/models/default --mode "$mode" "${flags[@]}" --export_fit="$fit" --threads 1 \
        "$sample" -o "$tag.npz" --bvh "$tag.bvh" > "$tag.log"
      "$mdvae" evaluate --gt "$sample" --pred "$tag.npz" -o "$tag" > /dev/null
      "$mdvae" import-bvh "$tag.bvh" -o "$tag.reimported.npz" >> "$tag.log" 2>&1
      "$mdvae" evaluate --gt "$sample" --pred "$tag.reimported.npz" -o "$tag.reimported" > /dev/null
      for label in "exported motion" "fused joints" "decoded params" "noisy input" "exported vs fused joints"; do
        r=$(row "$tag" "$label")
        [[ -n "$r" ]] && echo "| $name | $mode | $fit | $label | $r |" >> "$summary.tmp"
      done
      echo "| $name | $mode | $fit | BVH re-imported | $(row "$tag.reimported" "exported motion") |" >> "$summary.tmp"
    done
  done
done
mv "$summary.tmp" "$summary"
cat "$summary"
