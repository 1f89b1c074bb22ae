#!/usr/bin/env bash
# Installs the dependencies, builds, and runs every test suite:
#   1. the Release build's ctest run, every label but slow (the robust-walking campaigns and
#      the main job's walk over seeds and worlds, an hour and more: `ctest --test-dir build
#      -L slow`, docs/campaigns.md): cluster starts a one-node Slurm from Debian's packages
#      under the build tree, can boots qemu guests, python runs the Python package's pytest
#      suite and examples (scripts/build.sh python is the release build with the package);
#   2. a Debug build (clang) with AddressSanitizer + UndefinedBehaviorSanitizer running the unit tests;
#   3. the libFuzzer targets (clang) on the CAN frame decoder, the candump reader and the
#      calibration log readers, a bounded smoke run each (label fuzz);
#   4. `pip install .` into a fresh virtualenv, and the pytest suite and the examples against
#      the installed package (scripts/check-pip-install.sh).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=${HEXPLORER_JOBS:-2}
# Each stage's wall time goes to the log: CI's budget is 25 minutes on 2 cores.
stage() { local t=$SECONDS; "$@"; echo "test.sh: ${*:1:3} took $((SECONDS - t)) s (total $SECONDS s)"; }
stage "$root/scripts/install-deps.sh"
stage "$root/scripts/build.sh" python
stage ctest --test-dir "$root/build" -j "$jobs" -LE slow --output-on-failure --timeout 900
stage "$root/scripts/build.sh" asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  stage ctest --test-dir "$root/build-asan" -j "$jobs" -L unit -E InstallAndConsume \
  --output-on-failure --timeout 900
stage "$root/scripts/build.sh" fuzz
stage ctest --test-dir "$root/build-fuzz" -L fuzz --output-on-failure --timeout 900
stage "$root/scripts/check-pip-install.sh"
