#!/usr/bin/env bash
# Configures and builds into a build directory.
#   scripts/build.sh [release|python|asan|fuzz] (default: release)
# release → build/ (Release, tests and benchmarks); python → build/ with the Python package
# and its tests as well (HEXPLORER_WITH_PYTHON; the virtualenv of scripts/python-venv.sh in
# build/python-venv); asan → build-asan/ (clang, Debug with AddressSanitizer and
# UndefinedBehaviorSanitizer, the unit tests only); fuzz → build-fuzz/ (clang, the libFuzzer targets
# of tests/fuzz/ only).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
kind=${1:-release}
jobs=${HEXPLORER_JOBS:-2}
case "$kind" in
  release)
    cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release ;;
  python)
    py=$("$root/scripts/python-venv.sh" "$root/build/python-venv")
    cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHEXPLORER_WITH_PYTHON=ON \
      -DPython_EXECUTABLE="$py" ;;
  asan)
    # clang: its sanitizer build of the unit tests is quicker than GCC's (CI's budget), and
    # the tests then build warning-free with both compilers.
    cmake -S "$root" -B "$root/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
      -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
      -DHEXPLORER_SANITIZE=ON -DHEXPLORER_BUILD_BENCH=OFF -DHEXPLORER_BUILD_APPS=OFF ;;
  fuzz)
    cmake -S "$root" -B "$root/build-fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DHEXPLORER_FUZZ=ON \
      -DHEXPLORER_BUILD_TESTS=OFF -DHEXPLORER_BUILD_APPS=OFF -DHEXPLORER_BUILD_BENCH=OFF
    cmake --build "$root/build-fuzz" -j "$jobs" --target fuzz_can_frame fuzz_candump fuzz_calib_logs
    exit 0 ;;
  *) echo "build.sh: unknown build kind '$kind' (release|python|asan|fuzz)" >&2; exit 2 ;;
esac
if [ "$kind" = asan ]; then
  cmake --build "$root/build-asan" -j "$jobs" --target hexplorer_unit_tests
else
  cmake --build "$root/build" -j "$jobs"
fi
