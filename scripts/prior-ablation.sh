#!/usr/bin/env bash
# One ablation of the prior's training recipe on a fixed budget (docs/prior.md, "Ablations"):
#
#   scripts/prior-ablation.sh CORPUS OUT_ROOT NAME CONFIG [train flags...]
#
# trains CONFIG (a name or a .json) on MDVAE_ABLATION_WINDOWS evenly spaced training windows
# (default 6400: 100 steps of 64 per epoch) for MDVAE_ABLATION_EPOCHS epochs (default 10, so
# 1,000 steps; the learning-rate and KL schedules scale with it), then scores it with
# `mdvae reconstruct` on the corpus's validation split and on the same training windows'
# takes. OUT_ROOT/NAME/ holds the run, train.log and reconstruct-{val,train}.md;
# OUT_ROOT/ablations.csv gets one row (name, flags, minutes, val/train joint-slot error,
# frame-1 error, prior rollout, active units).
set -euo pipefail
corpus=${1:?usage: prior-ablation.sh CORPUS OUT_ROOT NAME CONFIG [train flags...]}
root=${2:?}; name=${3:?}; config=${4:?}
shift 4
mdvae=${MDVAE_BINARY:-./build/mdvae}
windows=${MDVAE_ABLATION_WINDOWS:-6400}
epochs=${MDVAE_ABLATION_EPOCHS:-10}
threads=${MDVAE_ABLATION_THREADS:-1}
run="$root/$name"
mkdir -p "$root"
rm -rf "$run"
start=$(date +%s)
"$mdvae" train --config "$config" --data "$corpus" --out "$run" --max_windows "$windows" \
  --epochs "$epochs" --threads "$threads" --progress=false "$@" > "$run.train.log" 2>&1
minutes=$(( ($(date +%s) - start) / 60 ))
mv "$run.train.log" "$run/train.log"
for split in val train; do
  "$mdvae" reconstruct --model "$run" --data "$corpus" --reconstruct_split "$split" \
    --max_windows 2000 --threads "$threads" --progress=false > "$run/reconstruct-$split.md" 2>/dev/null
done
value() { grep -F "| $2" "$run/reconstruct-$1.md" | head -1 | awk -F'|' '{gsub(/ /,"",$3); print $3}'; }
[[ -f "$root/ablations.csv" ]] ||
  echo "name,config,flags,minutes,val_mm,val_frame1_mm,val_frameT_mm,val_rollout_mm,train_mm,active_units" > "$root/ablations.csv"
echo "$name,$config,\"$*\",$minutes,$(value val 'joint slots, posterior mean'),$(value val 'joint slots, frame 1'),$(value val 'joint slots, frame T'),$(value val 'joint slots, prior rollout'),$(value train 'joint slots, posterior mean'),$(value val 'active latent' | cut -d' ' -f1)" >> "$root/ablations.csv"
tail -1 "$root/ablations.csv"
