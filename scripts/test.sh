#!/usr/bin/env bash
# The README's test command: install, build, run every test (ctest's summary, then pytest's
# line), then a 20 s smoke run of each fuzz target (scripts/fuzz.sh; its table).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh -DMDVAE_BUILD_BENCH=OFF
BUILD_DIR=${MDVAE_BUILD_DIR:-build}
cd "$BUILD_DIR"
rm -f python/pytest-summary.txt
status=0
ctest --output-on-failure -j "${MDVAE_JOBS:-$(nproc)}" --timeout 900 || status=$?
# ctest shows a passing test's output not at all: pytest's closing line (python/tests/conftest.py).
if [ -f python/pytest-summary.txt ]; then cat python/pytest-summary.txt; fi
cd - > /dev/null
echo "fuzz smoke (scripts/fuzz.sh ${MDVAE_FUZZ_SECONDS:-20}):"
bash scripts/fuzz.sh "${MDVAE_FUZZ_SECONDS:-20}" || status=$?
exit $status
