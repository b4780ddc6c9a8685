#!/usr/bin/env bash
# What a studio gets back: the joint error of a denoised clip written as BVH on the take's own
# rig, after re-import (issue #19, "the rig path measured"):
#
#   scripts/measure-rig-export.sh MODEL_DIR NOISY_DIR MANIFEST OUT_DIR [PER_RIG] [MDVAE]
#
# NOISY_DIR: noisy test clips of scripts/make-noisy-corpus.sh (one per take, named after it);
# MANIFEST: the dataset's manifest.csv (take -> source BVH). For PER_RIG (default 6) clips of
# each source folder (one folder = one studio rig; evenly spaced over its test takes in manifest
# order), three BVH files are written and
# re-imported with `mdvae import-bvh` (the same automatic joint map the corpus was built with),
# and each is scored with `mdvae evaluate` against the clip's ground truth:
#   gt-rig      the ground-truth body parameters exported on the rig: the floor the rig trip sets
#   denoised    `mdvae denoise --bvh --rig TAKE.bvh`: the written motion on the studio's skeleton
#   body        `mdvae denoise --bvh` on the body's own skeleton
# and the denoise output's own parameters ("exported motion" of the .npz) for reference.
# OUT_DIR/rig-export.csv has one row per clip x route; OUT_DIR/summary.md the means per rig. A
# clip whose commands fail is reported on stderr (its log in OUT_DIR/work/TAKE/log) and skipped.
# $MDVAE_DENOISE_FLAGS: further `mdvae denoise` flags (e.g. "--export_fit_rotation_accel_sigma 45
# --export_fit_smoothing_sweeps 2", the smoothing a rig at another rate wants; docs/denoising.md).
set -euo pipefail
model=${1:?usage: measure-rig-export.sh MODEL_DIR NOISY_DIR MANIFEST OUT_DIR [PER_RIG] [MDVAE]}
noisy=${2:?usage}
manifest=${3:?usage}
out=${4:?usage}
per_rig=${5:-6}
mdvae=${6:-./build/mdvae}
threads=(--threads "${MDVAE_THREADS:-1}")
read -r -a denoise_flags <<< "${MDVAE_DENOISE_FLAGS:-}"
mkdir -p "$out/work"

# mpjpe_of REPORT_CSV ROW: the MPJPE column of one row of an evaluate report.
mpjpe_of() {
  awk -F, -v row="$2" 'NR > 1 && $2 == row { print $4; exit }' "$1"
}

# measure_clip RIG TAKE SOURCE: the clip's rows in OUT_DIR/work/TAKE/rows.csv; non-zero when a
# command fails.
measure_clip() {
  local rig=$1 take=$2 source=$3
  local w="$out/work/$take"
  mkdir -p "$w"
  rm -f "$w/rows.csv"
  local clip="$noisy/$take.npz" fps
  # The ground truth's parameters as a sequence export-bvh reads.
  /usr/bin/python3 - "$clip" "$w/gt.npz" <<'EOF' || return 1
import sys, numpy as np
z = np.load(sys.argv[1])
np.savez(sys.argv[2], poses=z["gt_poses"], trans=z["gt_trans"], betas=z["gt_betas"],
         fps=z["fps"])
EOF
  "$mdvae" export-bvh "$w/gt.npz" -o "$w/gt-rig.bvh" --rig "$source" "${threads[@]}" 2> "$w/log" || return 1
  "$mdvae" denoise "$clip" -o "$w/denoised.npz" --model "$model" --bvh "$w/denoised-rig.bvh" \
    --rig "$source" "${denoise_flags[@]}" "${threads[@]}" 2>> "$w/log" || return 1
  "$mdvae" denoise "$clip" -o "$w/body.npz" --model "$model" --bvh "$w/denoised-body.bvh" \
    "${denoise_flags[@]}" "${threads[@]}" 2>> "$w/log" || return 1
  "$mdvae" evaluate --gt "$clip" --pred "$w/denoised.npz" -o "$w/npz" "${threads[@]}" > /dev/null 2>> "$w/log" || return 1
  echo "$rig,$take,denoise output parameters,$(mpjpe_of "$w/npz.csv" "exported motion")" >> "$w/rows.csv"
  echo "$rig,$take,fused joints,$(mpjpe_of "$w/npz.csv" "fused joints")" >> "$w/rows.csv"
  # A rig at another rate (the Daz-friendly CMU takes: 120 Hz) is written at its rate; the
  # re-import comes back to the clip's.
  fps=$(/usr/bin/python3 -c 'import sys, numpy as np; print(float(np.load(sys.argv[1])["fps"]))' "$clip") || return 1
  for route in gt-rig denoised-rig denoised-body; do
    "$mdvae" import-bvh "$w/$route.bvh" -o "$w/$route.npz" --resample_fps "$fps" "${threads[@]}" 2>> "$w/log" || return 1
    "$mdvae" evaluate --gt "$clip" --pred "$w/$route.npz" -o "$w/$route" "${threads[@]}" > /dev/null 2>> "$w/log" || return 1
    echo "$rig,$take,$route re-imported,$(mpjpe_of "$w/$route.csv" "exported motion")" >> "$w/rows.csv"
  done
}

csv="$out/rig-export.csv"
echo "rig,take,route,mpjpe_mm" > "$csv.tmp"
# One rig per source folder: "rig take source" lines of the test takes that have a noisy clip.
listing=$(awk -F, 'NR > 1 && $7 == "test" { n = split($2, d, "/"); print d[n - 2] "/" d[n - 1], $1, $2 }' "$manifest")
for rig in $(echo "$listing" | cut -d' ' -f1 | sort -u); do
  mapfile -t takes < <(echo "$listing" | awk -v r="$rig" '$1 == r { print $2 " " $3 }' |
    while read -r t s; do [[ -f "$noisy/$t.npz" ]] && echo "$t $s"; done)
  count=${#takes[@]}
  (( count > 0 )) || continue
  picks=$(( count < per_rig ? count : per_rig ))
  for (( i = 0; i < picks; i++ )); do
    read -r take source <<< "${takes[$(( i * count / picks ))]}"
    if measure_clip "$rig" "$take" "$source"; then
      cat "$out/work/$take/rows.csv" >> "$csv.tmp"
      echo "measure-rig-export: $rig $take done" >&2
    else
      echo "measure-rig-export: $rig $take failed (see $out/work/$take/log); skipped" >&2
    fi
  done
done
mv "$csv.tmp" "$csv"

/usr/bin/python3 - "$csv" "$out/summary.md" <<'EOF'
import csv, sys, collections
rows = list(csv.DictReader(open(sys.argv[1])))
routes = ["fused joints", "denoise output parameters", "denoised-body re-imported",
          "denoised-rig re-imported", "gt-rig re-imported"]
by = collections.defaultdict(list)
for r in rows:
    by[(r["rig"], r["route"])].append(float(r["mpjpe_mm"]))
rigs = sorted({r["rig"] for r in rows})
with open(sys.argv[2] + ".tmp", "w") as f:
    f.write("| rig | clips | " + " | ".join(routes) + " |\n")
    f.write("|---|---|" + "---|" * len(routes) + "\n")
    for rig in rigs:
        n = len(by[(rig, routes[0])])
        cells = ["%.1f" % (sum(v) / len(v)) if (v := by[(rig, r)]) else "n/a" for r in routes]
        f.write(f"| {rig} | {n} | " + " | ".join(cells) + " |\n")
import os
os.replace(sys.argv[2] + ".tmp", sys.argv[2])
print(open(sys.argv[2]).read())
EOF
