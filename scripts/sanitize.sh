#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (docs/fuzzing.md,
# "Sanitizer build"): the check before every release, too slow for every CI run.
#
#   scripts/sanitize.sh [ctest args...]
#
# Builds build-asan/ (g++, -O1 -g, -fsanitize=address,undefined, no recovery from UB, no
# Python module: python3 is not built with the sanitizer runtime) and runs ctest there.
# LibTorch, OpenBLAS and Ceres come from Debian uninstrumented, so their own memory is not
# checked; leaks are reported for everything, with fuzz/lsan-suppressions.txt naming the
# few one-time allocations of those libraries. Writes build-asan/sanitize-summary.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${MDVAE_ASAN_BUILD_DIR:-build-asan}
# Set before the build too: gtest_discover_tests runs the test program to list its tests.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_odr_violation=0:${ASAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan-suppressions.txt:print_suppressions=0:${LSAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
# EIGEN_MALLOC_ALREADY_ALIGNED=1: under AddressSanitizer Eigen stops trusting glibc's 16-byte
# malloc alignment and offsets its blocks by hand, while Debian's uninstrumented Ceres allocates
# them plainly; an Eigen object made in Ceres and freed in mdvae's code (ceres::GradientChecker's
# results) is then freed at the wrong address, a report that is the build's, not the code's.
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
flags+=" -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
MDVAE_BUILD_DIR="$build" bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" -DMDVAE_BUILD_PYTHON=OFF -DMDVAE_BUILD_BENCH=OFF
cd "$build"
start=$(date +%s)
status=0
ctest --output-on-failure -j "${MDVAE_JOBS:-$(nproc)}" --timeout 3600 "$@" > ctest.log 2>&1 || status=$?
{
  echo "sanitizer run of $(git -C .. rev-parse --short HEAD) on $(date -u +%F): $(( $(date +%s) - start )) s"
  grep -E "tests passed|tests failed|The following tests" -A20 ctest.log | head -40
} | tee sanitize-summary.txt
exit $status
