#!/usr/bin/env bash
# The browser UI (ui/, docs/ui.md). Usage: scripts/ui.sh build|test|fig5
# build  installs ui/node_modules from the committed lock file (npm ci) when it is missing or
#        was installed from another lock file, type-checks, and builds ui/dist/ (tandem ocs --ui)
# test   builds, runs the Vitest unit tests, then the end-to-end tests: headless Chromium
#        (/usr/bin/chromium, or $CHROMIUM) against a real `tandem onboard` and `tandem ocs`
#        (build/bin/tandem, or $TANDEM_BIN), and Fig. 5 (as fig5 below). Screenshots go to
#        build/ui-artifacts/ (or $TANDEM_UI_ARTIFACTS), failures' screenshots too.
# fig5   builds, then plays the paper's Fig. 5 through the browser against `tandem demo` (the
#        simulated site), prints the operator's actions per step, keeps screenshots of the site view.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

die() {
  echo "ui.sh: $*" >&2
  exit 1
}

need_node() {
  command -v node >/dev/null && command -v npm >/dev/null ||
    die "no node/npm on PATH: the UI needs Node.js >= 20.19 and npm >= 11 (docs/ui.md)"
  node -e 'const [a, b] = process.versions.node.split(".").map(Number); process.exit(a > 20 || (a === 20 && b >= 19) ? 0 : 1)' ||
    die "node $(node --version) is too old: Vite 8 needs Node.js >= 20.19 (docs/ui.md)"
}

# npm ci removes node_modules and installs exactly the lock file; it runs only when the lock file
# differs from the one node_modules was installed from (a stamp written after a successful install).
install() {
  local stamp=ui/node_modules/.tandem-lock.sha256 want
  want=$(sha256sum ui/package-lock.json | cut -d' ' -f1)
  if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
    return
  fi
  echo "ui.sh: npm ci (node_modules missing or installed from another package-lock.json)"
  (cd ui && npm ci --no-audit --no-fund --loglevel=error)
  echo "$want" >"$stamp"
}

build() {
  need_node
  install
  echo "ui.sh: typecheck"
  (cd ui && npx --no-install tsc -p tsconfig.json --noEmit)
  echo "ui.sh: vite build -> ui/dist"
  (cd ui && npx --no-install vite build --logLevel warn)
}

browser_env() {
  local bin=${TANDEM_BIN:-$root/build/bin/tandem}
  [ -x "$bin" ] || die "no $bin: build the C++ tree first (scripts/build.sh release), or set TANDEM_BIN"
  local browser=${CHROMIUM:-/usr/bin/chromium}
  [ -x "$browser" ] || die "no $browser: scripts/setup.sh installs Debian's chromium (or set CHROMIUM)"
  export TANDEM_BIN=$bin CHROMIUM=$browser
  export TANDEM_UI_ARTIFACTS=${TANDEM_UI_ARTIFACTS:-$root/build/ui-artifacts}
}

test_ui() {
  build
  browser_env
  rm -rf "$TANDEM_UI_ARTIFACTS"
  echo "ui.sh: unit tests (Vitest)"
  (cd ui && npx --no-install vitest run --reporter=dot)
  echo "ui.sh: end-to-end tests (headless Chromium, $TANDEM_BIN)"
  (cd ui && npx --no-install vitest run --config vitest.e2e.config.ts)
  play_fig5
  echo "ui.sh: screenshots in $TANDEM_UI_ARTIFACTS"
}

play_fig5() {
  echo "ui.sh: Fig. 5 through the browser against tandem demo ($TANDEM_BIN)"
  (cd ui && npx --no-install vitest run --config vitest.demo.config.ts)
}

fig5() {
  build
  browser_env
  play_fig5
  echo "ui.sh: screenshots in $TANDEM_UI_ARTIFACTS (fig5-*.png)"
}

case "${1:-}" in
  build) build ;;
  test) test_ui ;;
  fig5) fig5 ;;
  *)
    echo "usage: scripts/ui.sh build|test|fig5" >&2
    exit 2
    ;;
esac
