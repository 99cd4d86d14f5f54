#!/usr/bin/env bash
# Installs every Debian package Tandem needs to build, test and run. Idempotent: packages
# already present are left alone, so a second run costs one dpkg query.
# docs/dependencies.md says why each package is here.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev
  libfyaml-dev
  libboost-dev
  libcli11-dev
  libfmt-dev
  liblua5.4-dev
  chromium  # the UI's end-to-end tests drive it headless with playwright-core (scripts/ui.sh)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi

# The browser UI (ui/, scripts/ui.sh) builds with the machine's Node.js and npm: Vite 8 needs
# Node.js >= 20.19 and npm >= 11 (Debian 12's own nodejs is 18, too old for it).
if command -v node >/dev/null && command -v npm >/dev/null; then
  echo "setup: node $(node --version), npm $(npm --version) for the UI"
else
  echo "setup: warning: no node/npm: the UI (scripts/ui.sh) needs Node.js >= 20.19 and npm >= 11" >&2
fi
