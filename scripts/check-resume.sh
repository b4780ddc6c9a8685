#!/usr/bin/env bash
# Kill-and-resume check of `mdvae train` through the CLI (issue #4): the `cpu` config on the
# committed takes in data/mocap (--stride 1: 446 windows, batch 64: 7 steps per epoch, 3 epochs).
#  1. an uninterrupted run;
#  2. SIGTERM in the middle of epoch 2 (the trainer saves a mid-epoch checkpoint), --resume;
#  3. SIGKILL in the middle of epoch 2 (nothing saved: the last checkpoint is epoch 1's), --resume.
# Then every weight and optimizer array of the final checkpoint.npz is compared with run 1's.
# Usage: bash scripts/check-resume.sh [WORK_DIR]   (needs a build: bash scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
mdvae=${MDVAE_BIN:-build/mdvae}
work=${1:-$(mktemp -d)}
mkdir -p "$work"
"$mdvae" build-dataset data/mocap -o "$work/data" > /dev/null
train() {
  exec "$mdvae" train --config cpu --data "$work/data" --out "$1" --epochs 3 --max_windows 512 \
    --stride 1 --progress=false "${@:2}"
}
steps() {  # steps done in the run's newest checkpoint (0 if none)
  /usr/bin/python3 -c "import numpy as np,sys
try: print(int(np.load(sys.argv[1])['step']))
except Exception: print(0)" "$1/checkpoint.npz"
}
# Kills run $1 with signal $2 once its metrics.csv has epoch 1's row, then waits ~half an epoch.
interrupt() {
  (train "$1") > "$1.log" 2>&1 &  # exec: $! is mdvae itself
  local pid=$!
  until [ -f "$1/metrics.csv" ] && [ "$(wc -l < "$1/metrics.csv")" -ge 2 ]; do sleep 0.2; done
  sleep "${HALF_EPOCH_S:-1.5}"
  kill -"$2" "$pid"
  wait "$pid" || true
  echo "$2 at step $(steps "$1") saved"
}
t0=$(date +%s.%N)
(train "$work/full") > "$work/full.log" 2>&1
echo "uninterrupted run: $(echo "$(date +%s.%N) - $t0" | bc) s"
for sig in TERM KILL; do
  interrupt "$work/$sig" "$sig"
  (train "$work/$sig" --resume) >> "$work/$sig.log" 2>&1
done
/usr/bin/python3 - "$work" <<'EOF'
import numpy as np, sys
work = sys.argv[1]
full = np.load(f"{work}/full/checkpoint.npz")
ok = True
for run in ("TERM", "KILL"):
    other = np.load(f"{work}/{run}/checkpoint.npz")
    keys = [k for k in full.files if k != "train/seconds"]
    differ = [k for k in keys if k not in other.files or not np.array_equal(full[k], other[k])]
    print(f"{run}: {len(keys) - len(differ)}/{len(keys)} arrays bit-identical to the uninterrupted run"
          + (f"; differ: {differ[:5]}" if differ else ""))
    ok = ok and not differ
sys.exit(0 if ok else 1)
EOF
