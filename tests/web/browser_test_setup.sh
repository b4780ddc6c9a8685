# Sourced by the browser tests' run scripts (run_view_test.sh, run_study_report_test.sh) with
# TEST_NAME and WORK set, from the repository root: exits 77 (ctest: skipped) when chromium or
# node >= 20 is missing (scripts/install-deps.sh installs chromium), then installs playwright-core
# (tests/web/package-lock.json) with `npm ci` into WORK, once per lock file. Sets CHROMIUM.
CHROMIUM=${MDVAE_CHROMIUM:-/usr/bin/chromium}
if [ ! -x "$CHROMIUM" ]; then
  echo "$TEST_NAME: $CHROMIUM not found (scripts/install-deps.sh installs chromium); skipped"
  exit 77
fi
if ! command -v node > /dev/null || ! command -v npm > /dev/null ||
   [ "$(node -p 'process.versions.node.split(".")[0]')" -lt 20 ]; then
  echo "$TEST_NAME: node >= 20 and npm are needed (playwright-core); skipped"
  exit 77
fi
mkdir -p "$WORK"
lock_sum=$(sha256sum tests/web/package-lock.json | cut -d' ' -f1)
if [ "$(cat "$WORK/npm-ci.done" 2>/dev/null)" != "$lock_sum" ]; then
  cp tests/web/package.json tests/web/package-lock.json "$WORK/"
  (cd "$WORK" && npm ci --no-audit --no-fund --ignore-scripts > npm-ci.log 2>&1) ||
    { cat "$WORK/npm-ci.log"; exit 1; }
  echo "$lock_sum" > "$WORK/npm-ci.done"
fi
