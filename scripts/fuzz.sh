#!/usr/bin/env bash
# Fuzzes every parser that reads users' files (fuzz/, docs/fuzzing.md) with libFuzzer under
# AddressSanitizer + UndefinedBehaviorSanitizer:
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET ...]
#
# (default 20 s, every target). Builds fuzz/ with clang into build-fuzz/, makes the seed
# corpora from the repository's files (fuzz/make_seeds.py), then runs each target for that
# long on build-fuzz/corpus/<target> (kept between runs, so long runs build on each other),
# starting from the seeds and the inputs that once failed (fuzz/regressions/<target>/).
# Writes build-fuzz/fuzz-summary.md (per target: seconds, executions, coverage, corpus,
# findings) and prints it; an input that crashes, leaks, hangs (> 10 s) or needs more than
# 1 GiB is kept as build-fuzz/findings/<target>-* and the script exits 1.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
build=${MDVAE_FUZZ_BUILD_DIR:-build-fuzz}
mkdir -p "$build"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ > "$build/cmake.log" 2>&1 ||
    { cat "$build/cmake.log"; exit 1; }
fi
cmake --build "$build" -j "${MDVAE_JOBS:-$(nproc)}" > "$build/build.log" 2>&1 || { tail -40 "$build/build.log"; exit 1; }
rm -rf "$build/seeds"
/usr/bin/python3 fuzz/make_seeds.py . "$build/seeds"
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  for f in fuzz/*_fuzzer.cc; do targets+=("$(basename "$f" _fuzzer.cc)"); done
fi
mkdir -p "$build/findings" "$build/logs"
export TMPDIR=$(mktemp -d)
trap 'rm -rf "$TMPDIR"' EXIT
summary="$build/fuzz-summary.md"
{
  echo "| target | seconds | executions | exec/s | coverage (edges) | features | corpus | findings |"
  echo "|---|---|---|---|---|---|---|---|"
} > "$summary"
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  mkdir -p "$corpus"
  log="$build/logs/$t.log"
  seeds="$build/seeds/$t"
  mkdir -p "$seeds"
  # Inputs that once failed (fuzz/regressions/<target>/) run first on every run.
  regressions=()
  [[ -d fuzz/regressions/$t ]] && regressions=("fuzz/regressions/$t")
  before=$(ls "$build/findings" | wc -l)
  # -malloc_limit_mb: an allocation the input's size does not justify is a finding, not a
  # slow pass; -max_len 256 KiB holds the largest seed (the cut-down model, 240 KB).
  "$build/${t}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -max_len=262144 -print_final_stats=1 -artifact_prefix="$build/findings/$t-" "$corpus" "$seeds" "${regressions[@]}" \
    > "$log" 2>&1 || true
  after=$(ls "$build/findings" | wc -l)
  found=$((after - before))
  execs=$(grep -oP 'stat::number_of_executed_units:\s+\K[0-9]+' "$log" | tail -1 || true)
  rate=$(grep -oP 'stat::average_exec_per_sec:\s+\K[0-9]+' "$log" | tail -1 || true)
  cov=$(grep -oP '^#[0-9]+\s+\w+\s+cov: \K[0-9]+' "$log" | tail -1 || true)
  ft=$(grep -oP '^#[0-9]+\s+\w+\s+cov: [0-9]+ ft: \K[0-9]+' "$log" | tail -1 || true)
  echo "| $t | $seconds | ${execs:-?} | ${rate:-?} | ${cov:-?} | ${ft:-?} | $(ls "$corpus" | wc -l) | $found |" >> "$summary"
  if [[ $found -gt 0 ]]; then
    status=1
    echo "fuzz: $t: $found finding(s) in $build/findings; its log: $log" >&2
    grep -m3 -E 'ERROR|SUMMARY|unusable|uncaught|terminate' "$log" >&2 || true
  fi
done
cat "$summary"
exit $status
