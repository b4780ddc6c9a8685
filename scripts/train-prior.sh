#!/usr/bin/env bash
# The shipped prior's long training run, resumed from its checkpoint each time work continues:
#
#   scripts/train-prior.sh [MINUTES] [RUN_DIR] [CORPUS]
#
# MINUTES (default 120) of training, then a clean stop with a checkpoint (also on Ctrl-C or
# SIGTERM). RUN_DIR (default ../runs/prior-cpu-residual) holds checkpoint.npz, best.npz (best
# validation loss), metrics.csv and train.log; CORPUS (default ../datasets/corpus) is rebuilt
# by scripts/build-corpus.sh when absent. The recipe is $MDVAE_TRAIN_CONFIG (default
# configs/cpu-residual.json) with $MDVAE_TRAIN_FLAGS as further `mdvae train` flags (default
# "--train_mirror 0.5 --train_kl_max 8 --epochs 260 --train_schedule_epochs 100 --lr 5e-4": the
# augmentation the run has used since epoch 58, the KL weight it has used since epoch 100 (4 from
# epoch 90), epochs past the 100-epoch schedule at its final learning rate, and that rate halved
# once more from epoch 153 (base 5e-4 instead of the config's 1e-3: 6.25e-5 past the schedule),
# docs/prior.md; a resumed run needs the same ones to stay the same run). A new machine needs only this repository and ../shared: the
# corpus is rebuilt, and the run restarts from the committed copy of its checkpoint,
# metrics.csv and config.json (data/models/prior-run/ for cpu-residual, data/models/prior-wide/
# for wide-residual: the folder whose config.json has the config's name) when RUN_DIR is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:-120}
run=${2:-../runs/prior-cpu-residual}
corpus=${3:-../datasets/corpus}
mdvae=${MDVAE_BINARY:-./build/mdvae}
config=${MDVAE_TRAIN_CONFIG:-configs/cpu-residual.json}
config_name() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["name"])' "$1"; }
[[ -f "$corpus/manifest.csv" ]] || bash scripts/build-corpus.sh "$(dirname "$corpus")" "$mdvae"
# The committed copy of this config's run (data/models/*/ holding checkpoint.npz and a
# config.json of the same name), when RUN_DIR has none.
committed=""
for d in data/models/*/; do
  [[ -f "$d/checkpoint.npz" && -f "$d/config.json" ]] || continue
  [[ "$(config_name "$d/config.json")" == "$(config_name "$config")" ]] && committed=${d%/}
done
if [[ ! -f "$run/checkpoint.npz" && -n "$committed" ]]; then
  mkdir -p "$run"
  cp "$committed"/{checkpoint.npz,metrics.csv,config.json} "$run/"
fi
mkdir -p "$run"
"$mdvae" train --config "$config" --data "$corpus" --out "$run" --resume \
  --time_budget_minutes "$minutes" --threads "${MDVAE_TRAIN_THREADS:-$(nproc)}" --progress=false \
  ${MDVAE_TRAIN_FLAGS---train_mirror 0.5 --train_kl_max 8 --epochs 260 --train_schedule_epochs 100 --lr 5e-4} 2>&1 | tee -a "$run/train.log"
