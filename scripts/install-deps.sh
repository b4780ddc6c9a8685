#!/usr/bin/env bash
# Installs exactly the Debian 12 packages mdvae needs (idempotent).
#   libtorch-dev         LibTorch 1.13 (CPU): networks, autograd
#   libceres-dev         Ceres: retargeting and latent optimisation (pulls Eigen, glog, gflags)
#   libeigen3-dev libgflags-dev libgoogle-glog-dev
#   libgtest-dev libgmock-dev   tests;  libbenchmark-dev  bench/
#   libopenblas0-pthread the BLAS every speed figure assumes (4.7x ATLAS here), selected below
#   libgloo-dev          c10d ProcessGroupGloo for multi-process training
#   zlib1g-dev           deflate for .npz (zip) entries
#   nlohmann-json3-dev   JSON for configs, joint maps and provenance files
#   python3-numpy        the Python module's arrays; regenerates the numpy-written test fixtures
#   pybind11-dev python3-dev   build the Python module `mdvae` (python/; pybind11 pulls no headers)
#   python3-pytest       runs the Python module's tests (python/tests, from ctest)
#   cmake ninja-build g++
#   clang libclang-rt-14-dev   the fuzz targets (fuzz/, scripts/fuzz.sh: libFuzzer, ASan, UBSan)
#   chromium             the motion viewer's browser test (ctest view.chromium, tests/web/: headless,
#                        software WebGL); node >= 20 and npm run it (playwright-core), not installed here
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
PACKAGES=(cmake ninja-build g++ libtorch-dev libceres-dev libeigen3-dev libgflags-dev
  libgoogle-glog-dev libgtest-dev libgmock-dev libbenchmark-dev libopenblas0-pthread
  libgloo-dev zlib1g-dev nlohmann-json3-dev python3-numpy pybind11-dev python3-dev python3-pytest
  clang libclang-rt-14-dev chromium)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#PACKAGES[@]} packages present"
fi
# LibTorch calls whatever libblas.so.3 the alternatives system selects; ATLAS
# (pulled in by Ceres) is 4.7x slower here than OpenBLAS.
arch=$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || echo x86_64-linux-gnu)
for lib in libblas.so.3 liblapack.so.3; do
  target=/usr/lib/$arch/openblas-pthread/$lib
  if [ -e "$target" ]; then
    $SUDO update-alternatives --set "$lib-$arch" "$target" >/dev/null
  fi
done
echo "install-deps: libblas.so.3 -> $(readlink -f /usr/lib/$arch/libblas.so.3)"
