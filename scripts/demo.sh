#!/usr/bin/env bash
# The main job (README.md): installs what is needed, builds Tandem and the browser UI, and runs the
# demo of the paper's scenario: the robot on the simulated earthquake site, the operator station and
# the UI; it prints the address to open. Arguments go to `tandem demo` (docs/sim.md), e.g.
#   ./scripts/demo.sh --headless --operator examples/sim/fig5_operator.yaml
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh release
if [ -x scripts/ui.sh ]; then
  ./scripts/ui.sh build
fi
exec ./build/bin/tandem demo "$@"
