#!/usr/bin/env bash
# ctest study.chromium: runs a tiny `mdvae study` (two 45-frame takes cut from the shipped
# sample's ground truth, one val and one test; noisy, regression, gaussian; both protocols)
# and checks its report.html in headless chromium (study_report_chromium_test.mjs).
#   run_study_report_test.sh MDVAE_BINARY WORK_DIR [SCREENSHOT.png]
# Exits 77 (ctest: skipped) when chromium, node >= 20 or python3 with numpy is missing.
set -euo pipefail
cd "$(dirname "$0")/../.."
MDVAE=$1
WORK=$2
SHOT=${3:-$WORK/study-report.png}
TEST_NAME=study.chromium
# shellcheck source=tests/web/browser_test_setup.sh
source tests/web/browser_test_setup.sh
PYTHON=${MDVAE_PYTHON:-/usr/bin/python3}
if ! "$PYTHON" -c 'import numpy' 2> /dev/null; then
  echo "study.chromium: $PYTHON with numpy is needed to cut the tiny dataset; skipped"
  exit 77
fi
data=$WORK/study-data
rm -rf "$data" "$WORK/study"
mkdir -p "$data"
"$PYTHON" - "$data" <<'PY'
import sys, numpy as np
out = sys.argv[1]
s = np.load("data/samples/dataset-1_bye_active_001_joints-gaussian.npz")
rows = ["take,source,frames,fps,mean_residual_mm,max_residual_mm,split"]
for k, (take, split) in enumerate([("va", "val"), ("tb", "test")]):
    b = 45 * k
    np.savez(f"{out}/{take}.npz", poses=s["gt_poses"][b:b + 45].astype(np.float64),
             trans=s["gt_trans"][b:b + 45].astype(np.float64), betas=s["gt_betas"].astype(np.float64).reshape(-1),
             mocap_framerate=np.float64(30.0))
    rows.append(f"{take},sample,45,30,0,0,{split}")
open(f"{out}/manifest.csv", "w").write("\n".join(rows) + "\n")
PY
"$MDVAE" study --data "$data" -o "$WORK/study" --protocols joints-gaussian,estimator \
  --methods noisy,regression,gaussian --model data/models/default --threads 1 --progress=false
MDVAE_CHROMIUM="$CHROMIUM" node tests/web/study_report_chromium_test.mjs "$WORK" "$WORK/study/report.html" "$SHOT"
