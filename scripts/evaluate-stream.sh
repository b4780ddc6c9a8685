#!/usr/bin/env bash
# Live denoising's accuracy (docs/denoising.md "Streaming"): every file of a noisy test folder
# written by scripts/make-noisy-corpus.sh replayed frame by frame by `mdvae stream` for each
# look-ahead, beside the offline regression of the same files, each scored by `mdvae evaluate`
# against the files' own ground truth:
#
#   scripts/evaluate-stream.sh MODEL_DIR NOISY_ROOT OUT_DIR [PROTOCOL] [MDVAE_BINARY]
#
# PROTOCOL (default estimator) picks NOISY_ROOT/PROTOCOL/$SPLIT (SPLIT default test; val tunes);
# $LOOKAHEADS (default "0 3 10") the look-aheads, $STREAM_HOP (default 1) the hop,
# $STREAM_CONTEXT (default 0: the model's window) the frames each push denoises. One BLAS thread, as a live session runs.
# Writes OUT_DIR/<row>/ (the outputs) and OUT_DIR/<row>.eval.txt (evaluate's table) and prints
# one markdown table: MPJPE, acceleration error and magnitude, the MPJPE of the fastest tenth of
# windows (by ground-truth joint speed), and the streams' ms per frame.
set -euo pipefail
model=${1:?usage: evaluate-stream.sh MODEL_DIR NOISY_ROOT OUT_DIR [PROTOCOL] [MDVAE]}
noisy=${2:?usage}
out=${3:?usage}
protocol=${4:-estimator}
mdvae=${5:-./build/mdvae}
test_in="$noisy/$protocol/${SPLIT:-test}"
[[ -d "$test_in" ]] || { echo "evaluate-stream: $test_in: not found (scripts/make-noisy-corpus.sh writes it)" >&2; exit 1; }
mkdir -p "$out"

# "MPJPE | accel err | Accel" of the first mean row labelled exactly `label` in an evaluate table.
row_of() {
  awk -F'|' -v want="$2" '{ gsub(/^ +| +$/, "", $2); gsub(/^ +| +$/, "", $3) }
    $2 == "mean" && $3 == want && !done { printf "%.1f | %.2f | %.2f", $5, $8, $10; done = 1 }' "$1"
}
# The MPJPE of the fastest tenth of windows, for `label`.
fast_of() {
  awk -F'|' -v want="$2" '{ gsub(/^ +| +$/, "", $2); gsub(/^ +| +$/, "", $3) }
    $2 == "mean" && index($3, want) == 1 && $3 ~ /fastest/ && !done { printf "%.1f", $5; done = 1 }' "$1"
}

score() {  # name: the table goes to OUT_DIR/name.eval.txt
  "$mdvae" evaluate --gt "$test_in" --pred "$out/$1" -o "$out/$1.report" --eval_fast_fraction 0.1 \
    --progress=false > "$out/$1.eval.txt" 2> /dev/null
}
line() {  # label file row
  echo "| $1 | $(row_of "$2" "$3") | $(fast_of "$2" "$3") | ${4:-–} |"
}

echo "| output | MPJPE (mm) | accel err (m/s^2) | Accel (m/s^2) | fastest 10%: MPJPE (mm) | ms per frame |"
echo "|---|---|---|---|---|---|"
"$mdvae" denoise --model "$model" --threads 1 "$test_in" -o "$out/offline" --progress=false > /dev/null
score offline
line "noisy input" "$out/offline.eval.txt" "noisy input"
line "ground truth" "$out/offline.eval.txt" "ground truth"
for l in ${LOOKAHEADS:-0 3 10}; do
  name="stream_L$l"
  ms=$("$mdvae" stream --model "$model" --threads 1 --stream_lookahead "$l" --stream_hop "${STREAM_HOP:-1}" \
         --stream_context "${STREAM_CONTEXT:-0}" \
         "$test_in" -o "$out/$name" | sed -nE 's/.*: ([0-9.]+) ms per frame.*/\1/p' | tail -1 | xargs printf '%.1f')
  score "$name"
  line "stream, L = $l" "$out/$name.eval.txt" "fused joints" "$ms"
done
line "offline regression, fused joints" "$out/offline.eval.txt" "fused joints"
line "offline regression, exported motion" "$out/offline.eval.txt" "exported motion"
