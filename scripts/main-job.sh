#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job into out/.
# Until the physics simulation exists, the main job is the kinematics demo: a leg's
# FK/IK at the home pose and the workspace pictures.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" release
mkdir -p "$root/out"
"$root/build/apps/hexplorer-kinematics/hexplorer-kinematics" \
  --model "$root/models/hexplorer.urdf" --out "$root/out"
echo "main job: results in $root/out"
