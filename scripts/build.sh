#!/usr/bin/env bash
# Configures and builds into a build directory.
#   scripts/build.sh [release|asan]      (default: release)
# release → build/ (Release, tests and benchmarks); asan → build-asan/ (Debug with
# AddressSanitizer and UndefinedBehaviorSanitizer, tests only).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
kind=${1:-release}
jobs=${HEXPLORER_JOBS:-2}
case "$kind" in
  release)
    cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release ;;
  asan)
    cmake -S "$root" -B "$root/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
      -DHEXPLORER_SANITIZE=ON -DHEXPLORER_BUILD_BENCH=OFF -DHEXPLORER_BUILD_APPS=OFF ;;
  *) echo "build.sh: unknown build kind '$kind' (release|asan)" >&2; exit 2 ;;
esac
dir="$root/build"; [ "$kind" = asan ] && dir="$root/build-asan"
cmake --build "$dir" -j "$jobs"
