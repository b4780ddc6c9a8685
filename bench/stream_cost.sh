#!/usr/bin/env bash
# Per-frame cost of live denoising (`mdvae stream`, runtime/streaming_denoiser.h): the shipped
# sample replayed frame by frame through the streamer RUNS times (default 5) for each look-ahead
# and hop, one BLAS thread, printed as min / median of the mean ms per pushed frame, and the
# slowest single push seen. The model's load is not counted (a live session pays it once).
#
#   bash bench/stream_cost.sh [RUNS] [SAMPLE.npz] [MODEL_DIR]     (after scripts/build.sh)
#
# Configurations: $CONFIGS, pairs L:HOP (default "0:1 3:1 10:1 3:2 3:4"); $STREAM_FLAGS, further
# `mdvae stream` flags for every run (e.g. "--stream_half_precision --stream_context 21").
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
sample=${2:-data/samples/dataset-1_bye_active_001_joints-gaussian.npz}
model=${3:-data/models/default}
build=${MDVAE_BUILD_DIR:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

echo "sample: $sample, model: $model, $runs runs each; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '| look-ahead L | hop | ms per frame min / median | slowest push (ms) |\n|---|---|---|---|\n'
for cfg in ${CONFIGS:-0:1 3:1 10:1 3:2 3:4}; do
  IFS=: read -r lookahead hop <<< "$cfg"
  for ((i = 0; i < runs; ++i)); do
    # "stream: ... hop H: X ms per frame (slowest push Y ms) -> OUT"
    "$build/mdvae" stream --model "$model" --threads 1 --stream_lookahead "$lookahead" --stream_hop "$hop" ${STREAM_FLAGS:-} \
        "$sample" -o "$out/s.npz" | sed -E 's/.*: ([0-9.]+) ms per frame \(slowest push ([0-9.]+) ms\).*/\1 \2/'
  done > "$out/runs"
  sort -n "$out/runs" | awk -v l="$lookahead" -v h="$hop" '{ v[NR] = $1; if ($2 > s) s = $2 }
    END { m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2;
          printf "| %d | %d | %.2f / %.2f | %.1f |\n", l, h, v[1], m, s }'
done
