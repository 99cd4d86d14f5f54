#!/usr/bin/env bash
# The project's test command (README.md): installs what is needed, builds, runs every test,
# the browser UI's unit and end-to-end tests (scripts/ui.sh), then the C++ tests again under
# AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh release
ctest --test-dir build -j 2 --output-on-failure
./scripts/ui.sh test
./scripts/build.sh sanitize
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -j 2 --output-on-failure
