#!/usr/bin/env bash
# The README's main job: install, build, and run the shipped default.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/mdvae demo "$@"
