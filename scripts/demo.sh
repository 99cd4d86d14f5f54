#!/usr/bin/env bash
# The main job (README.md): installs what is needed, builds, and runs the demo.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh release
exec ./build/bin/t01_first_behavior "$@"
