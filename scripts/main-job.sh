#!/usr/bin/env bash
# The README's main job: install, build, and run the shipped default: the open body is
# generated if absent, the shipped denoiser (data/models/default) denoises the shipped noisy
# sample (data/samples/), and `evaluate` prints the table against the sample's ground truth.
# Outputs: build/sample_denoised.npz and build/sample_denoised.bvh (open it in any DCC tool).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# Only the program it runs: the test suite and benchmarks are not compiled for the main job.
MDVAE_BUILD_TARGET=mdvae bash scripts/build.sh -DMDVAE_BUILD_BENCH=OFF
sample=${1:-data/samples/dataset-1_bye_active_001_joints-gaussian.npz}
[[ -f data/body/neutral.npz ]] || ./build/mdvae make-body -o data/body
./build/mdvae denoise --model data/models/default "$sample" -o build/sample_denoised.npz \
  --bvh build/sample_denoised.bvh
./build/mdvae evaluate --gt "$sample" --pred build/sample_denoised.npz
