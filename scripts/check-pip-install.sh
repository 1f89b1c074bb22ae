#!/usr/bin/env bash
# `pip install .` as a user does it (docs/python.md): a fresh virtualenv (python3 -m venv),
# the package built from this tree by pip (scikit-build-core and nanobind from PyPI, pinned
# in pyproject.toml; every part this machine has, linked statically), then the pytest
# suite and the examples against the installed package, comparing with the C++ programs
# of build/ (scripts/build.sh python first).  Prints how long the pip build took.
#   scripts/check-pip-install.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=${HEXPLORER_JOBS:-2}
py=${HEXPLORER_PYTHON:-/usr/bin/python3}
[ -x "$py" ] || py=$(command -v python3)
work="$root/build/pip-check"
rm -rf "$work"
mkdir -p "$work"
"$py" -m venv "$work/venv"
pip=("$work/venv/bin/python" -m pip --disable-pip-version-check)
# The tests' and examples' own tools (the package needs numpy only).
"${pip[@]}" install --quiet pytest==9.2.0 matplotlib==3.11.2
start=$(date +%s)
CMAKE_BUILD_PARALLEL_LEVEL=$jobs "${pip[@]}" install --quiet "$root"
echo "check-pip-install: pip install . took $(( $(date +%s) - start )) s on $jobs jobs"
tests="$root/build/python/tests"
[ -x "$tests/kinematics_dump" ] || { echo "check-pip-install: no $tests/kinematics_dump (scripts/build.sh python)" >&2; exit 2; }
# Outside the source tree, with no PYTHONPATH: the installed package is the one imported.
cd "$work"
run=(env -u PYTHONPATH HEXPLORER_KINEMATICS_DUMP="$tests/kinematics_dump"
     HEXPLORER_SIM_APP="$root/build/apps/hexplorer-sim/hexplorer-sim"
     HEXPLORER_CALIBRATE_APP="$root/build/apps/hexplorer-calibrate/hexplorer-calibrate"
     HEXPLORER_CAMPAIGN_APP="$root/build/apps/hexplorer-campaign/hexplorer-campaign"
     MPLBACKEND=Agg "$work/venv/bin/python")
"${run[@]}" - "$root" <<'PY'
import sys, hexplorer
print("check-pip-install: hexplorer from", hexplorer.__file__, "with the parts", *hexplorer.parts)
root = sys.argv[1]
if hexplorer.__file__.startswith((root + "/python/", root + "/build/python/")):
    sys.exit("check-pip-install: imported the tree's package, not the installed one")
# scripts/install-deps.sh installed every dependency: the probe must have found every part.
missing = {"sim", "bullet", "render", "calib", "campaign"} - set(hexplorer.parts)
if missing:
    sys.exit(f"check-pip-install: the wheel lacks the parts {sorted(missing)}")
PY
"${run[@]}" -m pytest -q -p no:cacheprovider "$root/python/tests"
"${run[@]}" "$root/examples/python/walk_and_plot.py" --out "$work"
"${run[@]}" "$root/examples/python/duty_factor_sweep.py" --out "$work" --check "$root/docs/results.md"
echo "check-pip-install: passed"
