#!/usr/bin/env bash
# The README's test command: install, build, run every test (ctest summary last).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh -DMDVAE_BUILD_BENCH=OFF
BUILD_DIR=${MDVAE_BUILD_DIR:-build}
cd "$BUILD_DIR"
ctest --output-on-failure -j "${MDVAE_JOBS:-$(nproc)}" --timeout 900
