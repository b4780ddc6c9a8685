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
# Seeds are the manifest line numbers, so re-runs reproduce every file; existing files
# are skipped.
set -euo pipefail
dataset=${1:?usage: make-noisy-corpus.sh DATASET OUT_DIR [MDVAE_BINARY]}
out=${2:?usage: make-noisy-corpus.sh DATASET OUT_DIR [MDVAE_BINARY]}
mdvae=${3:-./build/mdvae}
manifest="$dataset/manifest.csv"
[[ -f "$manifest" ]] || { echo "make-noisy-corpus: $manifest: not found" >&2; exit 1; }

corrupt() {  # take protocol seed out_file
  [[ -f "$4" ]] && return 0
  mkdir -p "$(dirname "$4")"
  "$mdvae" corrupt "$dataset/$1.npz" -o "$4" --protocol "$2" --seed "$3" --progress=false >/dev/null
}

line=0
train_index=0
protocols=(joints-gaussian estimator)
while IFS=, read -r take _source _frames _fps _mean _max split _rest; do
  line=$((line + 1))
  [[ $line -eq 1 ]] && continue  # header
  case "$split" in
    train)
      if (( train_index % 2 == 0 )); then
        p=${protocols[$(( (train_index / 2) % 2 ))]}
        corrupt "$take" "$p" "$line" "$out/finetune/$take.npz"
      fi
      train_index=$((train_index + 1)) ;;
    val|test)
      for p in "${protocols[@]}"; do corrupt "$take" "$p" "$line" "$out/$p/$split/$take.npz"; done ;;
  esac
done < "$manifest"
echo "make-noisy-corpus: $(find "$out" -name '*.npz' | wc -l) files under $out"
