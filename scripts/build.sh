#!/usr/bin/env bash
# Configures and builds mdvae (Release) in build/. Extra args go to cmake's configure step;
# MDVAE_BUILD_TARGET (e.g. "mdvae") builds that target alone instead of everything.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${MDVAE_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$BUILD_DIR" -j "${MDVAE_JOBS:-$(nproc)}" ${MDVAE_BUILD_TARGET:+--target "$MDVAE_BUILD_TARGET"}
