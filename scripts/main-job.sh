#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job into out/:
#  - a 60 s scripted walk (forward, crab at several headings, turn in place, translation
#    with rotation, an abrupt heading change) on the Bullet physics backend (the leg nodes
#    and the brain on the drives' models inside a btMultiBody on the ground; homed on a
#    stand and lowered first, the walk's time line starts after that): telemetry, report,
#    plots and the video out/walk.mp4 (1280x720, 30 fps, rendered off-screen);
#  - a leg's FK/IK at the home pose and the workspace pictures.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" release
mkdir -p "$root/out/plots" "$root/out/kinematics"
"$root/build/apps/hexplorer-sim/hexplorer-sim" --backend bullet \
  --model "$root/models/hexplorer.urdf" --commands "$root/examples/scripted_walk.csv" \
  --duration 60 --telemetry "$root/out/telemetry.csv" --report "$root/out/report.json" \
  --plots "$root/out/plots" --video "$root/out/walk.mp4"
"$root/build/apps/hexplorer-kinematics/hexplorer-kinematics" \
  --model "$root/models/hexplorer.urdf" --out "$root/out/kinematics"
echo "main job: results in $root/out"
