#!/usr/bin/env bash
# Wall time of a fresh process denoising the shipped sample in regression mode, the way a
# pipeline that calls the denoiser per file pays it: mdvae-denoise (no LibTorch) against
# `mdvae denoise --mode regression`, RUNS runs each (default 10) after one warm-up run that is
# not counted (the page cache holds the binaries and files, as it does for a farm), printed as
# min / median / max in milliseconds. Also counts the shared libraries each loads (ldd).
#
#   bash bench/runtime_startup.sh [RUNS] [SAMPLE.npz] [MODEL_DIR]     (after scripts/build.sh)
#
# MODEL_DIR defaults to the shipped data/models/default; data/models/denoiser-cpu is the
# smaller denoiser for per-file latency.
#
# OPENBLAS_NUM_THREADS=1 and one job on the machine give the steadiest figures; the script
# leaves the environment as it is and prints what it ran with.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-10}
sample=${2:-data/samples/dataset-1_bye_active_001_joints-gaussian.npz}
model=${3:-data/models/default}
build=${MDVAE_BUILD_DIR:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# "wall_ms cpu_ms" of `"$@"`, one line per run (the warm-up run first, discarded); cpu =
# user + system time, which another job on the machine inflates far less than the wall time.
time_runs() {
  "$@" > /dev/null
  for ((i = 0; i < runs; ++i)); do
    local t0 t1
    t0=$(date +%s%N)
    /usr/bin/time -f '%U %S' -o "$out/time" "$@" > /dev/null
    t1=$(date +%s%N)
    awk -v wall=$(((t1 - t0) / 1000000)) '{ printf "%d %d\n", wall, ($1 + $2) * 1000 }' "$out/time"
  done
}

summary() {  # min / median / max of column $1 of stdin
  awk -v c="$1" '{ print $c }' | sort -n |
    awk '{ v[NR] = $1 } END { m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2;
                               printf "%d / %g / %d", v[1], m, v[NR] }'
}

echo "sample: $sample, model: $model, $runs runs each after one warm-up; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-unset} OPENBLAS_CORETYPE=${OPENBLAS_CORETYPE:-unset}"
printf '| program | shared libraries | wall ms min / median / max | CPU ms (user + sys) min / median / max |\n|---|---|---|---|\n'
for prog in lean full; do
  if [[ $prog == lean ]]; then
    cmd=("$build/mdvae-denoise" --model "$model" "$sample" -o "$out/lean.npz")
    bin="$build/mdvae-denoise"
    name='`mdvae-denoise`'
  else
    cmd=("$build/mdvae" denoise --model "$model" --mode regression "$sample" -o "$out/full.npz")
    bin="$build/mdvae"
    name='`mdvae denoise --mode regression`'
  fi
  [[ -x $bin ]] || { echo "$bin: not built (bash scripts/build.sh)" >&2; exit 1; }
  libs=$(ldd "$bin" | wc -l)
  time_runs "${cmd[@]}" > "$out/runs"
  printf '| %s | %s | %s | %s |\n' "$name" "$libs" "$(summary 1 < "$out/runs")" "$(summary 2 < "$out/runs")"
done
echo "libtorch/libc10 in mdvae-denoise's ldd: $(ldd "$build/mdvae-denoise" | grep -c -E 'libtorch|libc10' || true)"
