#!/usr/bin/env bash
# Peak memory (maximum resident set) and wall time of `mdvae denoise` and of the LibTorch-free
# `mdvae-denoise` on long clips, the figures of docs/denoising.md "Long clips": each clip is
# the shipped 4 cm sample played forwards and backwards until it is FRAMES long (so that it
# stays continuous), denoised in regression mode on one thread by each program, once in
# segments (--segment_seconds 300, the default, each segment written as it is done) and once
# whole (--segment_seconds 0). $PROGRAMS picks the programs (default "mdvae mdvae-denoise").
#
#   bash bench/long_clip_memory.sh [FRAMES...]      (default 2000 20000 100000; after scripts/build.sh)
#
# Needs /usr/bin/time (Debian's `time` package) and numpy.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${MDVAE_BUILD_DIR:-build}
sample=data/samples/dataset-1_bye_active_001_joints-gaussian.npz
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[[ $# -gt 0 ]] || set -- 2000 20000 100000
printf '%-14s  %-8s  %-9s  %12s  %8s\n' program frames segments peak_MiB wall_s
for frames in "$@"; do
  /usr/bin/python3 - "$sample" "$frames" "$work/long.npz" <<'EOF'
import sys
import numpy as np
d = np.load(sys.argv[1])
n = int(sys.argv[2])
order = np.concatenate([np.arange(len(d["joints"])), np.arange(len(d["joints"]) - 2, 0, -1)])
index = np.resize(order, n)
np.savez(sys.argv[3], joints=d["joints"][index], mask=d["mask"][index], fps=d["fps"], protocol=d["protocol"])
EOF
  for program in ${PROGRAMS:-mdvae mdvae-denoise}; do
    command=("$build/$program")
    [[ $program == mdvae ]] && command+=(denoise)
    for segments in 300 0; do
      OPENBLAS_NUM_THREADS=1 /usr/bin/time -f '%M %e' -o "$work/time" "${command[@]}" \
        --model data/models/default "$work/long.npz" -o "$work/out.npz" --threads 1 --progress=false \
        --segment_seconds "$segments" > /dev/null
      read -r kb wall < "$work/time"
      awk -v p="$program" -v f="$frames" -v s="$([[ $segments == 0 ]] && echo whole || echo "${segments} s")" \
        -v kb="$kb" -v w="$wall" 'BEGIN { printf "%-14s  %-8s  %-9s  %12.0f  %8s\n", p, f, s, kb / 1024, w }'
      rm -f "$work/out.npz"
    done
  done
done
