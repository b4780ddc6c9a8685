#!/usr/bin/env bash
# The README's test command: install, build, run every test (ctest's summary, then pytest's line).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh -DMDVAE_BUILD_BENCH=OFF
BUILD_DIR=${MDVAE_BUILD_DIR:-build}
cd "$BUILD_DIR"
rm -f python/pytest-summary.txt
ctest --output-on-failure -j "${MDVAE_JOBS:-$(nproc)}" --timeout 900
# ctest shows a passing test's output not at all: pytest's closing line (python/tests/conftest.py).
if [ -f python/pytest-summary.txt ]; then cat python/pytest-summary.txt; fi
