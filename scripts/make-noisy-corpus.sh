#!/usr/bin/env bash
# Writes noisy observation files (with ground truth) for the denoiser from a dataset
# built by `mdvae build-dataset`: DATASET/manifest.csv + one AMASS .npz per take.
#
#   scripts/make-noisy-corpus.sh DATASET OUT_DIR [MDVAE_BINARY]
#
# OUT_DIR/finetune/    every other train take, alternately joints-gaussian and estimator
#                      noise (what `mdvae finetune --noisy` reads: no clean data is used)
# OUT_DIR/<protocol>/{val,test}/   every val and test take under both protocols (the
#                      validation split tunes the smoother baseline; test is reported)
# One `mdvae corrupt` call per folder; its k-th input gets seed BASE + k (bases below), so
# re-runs reproduce every file. A folder that already holds all its files is skipped.
set -euo pipefail
dataset=${1:?usage: make-noisy-corpus.sh DATASET OUT_DIR [MDVAE_BINARY]}
out=${2:?usage: make-noisy-corpus.sh DATASET OUT_DIR [MDVAE_BINARY]}
mdvae=${3:-./build/mdvae}
manifest="$dataset/manifest.csv"
[[ -f "$manifest" ]] || { echo "make-noisy-corpus: $manifest: not found" >&2; exit 1; }

# takes SPLIT [EVERY OFFSET]: the split's takes in manifest order, every EVERY-th from OFFSET.
takes() {
  awk -F, -v want="$1" -v every="${2:-1}" -v offset="${3:-0}" \
    'NR > 1 && $7 == want { if (n++ % every == offset) print $1 }' "$manifest"
}

corrupt() {  # protocol seed_base out_dir take...
  local protocol=$1 seed=$2 dir=$3
  shift 3
  if [[ -d "$dir" && $(find "$dir" -name '*.npz' | wc -l) -eq $# ]]; then return 0; fi
  local files=()
  for t in "$@"; do files+=("$dataset/$t.npz"); done
  mkdir -p "$dir"
  "$mdvae" corrupt "${files[@]}" -o "$dir" --protocol "$protocol" --seed "$seed" --progress=false \
    > "$dir.log"
}

# Fine-tuning clips: train takes 0, 4, 8, ... with joints-gaussian, 2, 6, 10, ... with estimator.
corrupt joints-gaussian 1000 "$out/finetune/joints-gaussian" $(takes train 4 0)
corrupt estimator 2000 "$out/finetune/estimator" $(takes train 4 2)
base=3000
for split in val test; do
  for p in joints-gaussian estimator; do
    corrupt "$p" "$base" "$out/$p/$split" $(takes "$split")
    base=$((base + 1000))
  done
done
echo "make-noisy-corpus: $(find "$out" -name '*.npz' | wc -l) files under $out"
