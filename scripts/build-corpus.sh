#!/usr/bin/env bash
# Rebuilds the prior's training corpus on a new machine, from ../shared/data (read-only):
#
#   scripts/build-corpus.sh [WORK_DIR] [MDVAE_BINARY]      (default WORK_DIR: ../datasets)
#
# 1. extracts ../shared/data/archives/*.tar.xz into WORK_DIR/extra (once);
# 2. `mdvae build-dataset` over every source into WORK_DIR/corpus: Bandai Namco datasets 1
#    and 2 (the shared folder and the archive's ids 000, 003, ...), CMU's Daz-friendly takes
#    (six subjects; salsa, martial arts, Indian dance) and the three CMU 131 takes, which stay
#    in test as they always have. Splits are by group (docs/prior.md, "Corpus"): whole Bandai
#    content x style groups and whole CMU subjects or styles are held out from training.
# Takes already imported are not fitted again, so an interrupted run resumes.
set -euo pipefail
cd "$(dirname "$0")/.."
shared=../shared/data
work=${1:-../datasets}
mdvae=${2:-./build/mdvae}
[[ -d "$shared/bandai" ]] || { echo "build-corpus: $shared/bandai: not found" >&2; exit 1; }
mkdir -p "$work/extra"
for archive in "$shared"/archives/*.tar.xz; do
  stamp="$work/extra/.$(basename "$archive").done"
  [[ -f "$stamp" ]] && continue
  echo "build-corpus: extracting $archive"
  tar xJf "$archive" -C "$work/extra"
  touch "$stamp"
done
sources=("$shared/bandai" "$shared/cmu")
for d in "$work/extra/bandai-ds2-ids0" "$work/extra/cmu-daz"; do
  [[ -d "$d" ]] && sources+=("$d")
done
"$mdvae" build-dataset "${sources[@]}" -o "$work/corpus" --test_dirs "$shared/cmu" \
  --dataset_workers "${MDVAE_JOBS:-$(nproc)}"
