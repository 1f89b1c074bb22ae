#!/usr/bin/env bash
# Makes (or keeps) the virtualenv the build tree's Python package is built and tested with:
# Debian's python3 (python3-venv, python3-dev) and the pinned tools of
# python/requirements-dev.txt from PyPI (nanobind, scikit-build-core, numpy, pytest,
# matplotlib).  Prints the interpreter's path.
#   scripts/python-venv.sh DIR
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir=${1:?usage: scripts/python-venv.sh DIR}
py=${HEXPLORER_PYTHON:-/usr/bin/python3}
[ -x "$py" ] || py=$(command -v python3)
req="$root/python/requirements-dev.txt"
stamp="$dir/.requirements"
if [ -x "$dir/bin/python" ] && cmp -s "$req" "$stamp"; then
  echo "$dir/bin/python"
  exit 0
fi
rm -rf "$dir"
"$py" -m venv "$dir" >&2
"$dir/bin/python" -m pip install --quiet --disable-pip-version-check -r "$req" >&2
cp "$req" "$stamp"
echo "$dir/bin/python"
