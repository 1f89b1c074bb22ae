#!/usr/bin/env bash
# The distributed robot on a real CAN bus: hexplorer-legnode (six leg boards on the plant)
# and hexplorer-robot (the brain) as two processes on IFACE, a scripted walk, then
# robot_run_check on the robot's report and its candump recording.
#
#   robot_over_can.sh BUILD_DIR SOURCE_DIR IFACE TIME_SCALE
#
# ctest runs it inside the VM (tests/can/vm/run-in-vm.sh) on vcan0; where AF_CAN exists
# natively it runs on a vcan directly.  Outputs go to $HEXPLORER_VM_OUT (or a temp dir).
set -u
build=$1 src=$2 iface=$3 scale=$4
out=${HEXPLORER_VM_OUT:-$(mktemp -d)}
robot=$build/apps/hexplorer-robot/hexplorer-robot
legnode=$build/apps/hexplorer-legnode/hexplorer-legnode
check=$build/tests/can/robot_run_check

# The robot starts once the leg boards say they are on the bus (--ready-fd): its homing
# clock then never runs while they are still starting up.
ready=$(mktemp -d)/legnode.ready
mkfifo "$ready"
"$legnode" --can "$iface" --time-scale "$scale" --exit-after-halt 0.2 --duration 1000 \
  --ready-fd 3 3>"$ready" >"$out/legnode.txt" 2>&1 &
legnode_pid=$!
if ! read -r said <"$ready" || [ "$said" != ready ]; then  # end-of-file: it exited first
  wait "$legnode_pid"
  echo "FAIL: hexplorer-legnode exited ($?) before it was on the bus:"; cat "$out/legnode.txt"; exit 1
fi
rm -rf "${ready%/*}"
t0=$(date +%s%N)
"$robot" --can "$iface" --time-scale "$scale" --commands "$src/tests/can/data/robot_walk.csv" \
  --bring-up-timeout 300 --record "$out/robot.log" --report "$out/robot.json"
robot_rc=$?
t1=$(date +%s%N)
# the leg boards exit on their own once every leg has been halted for 0.2 s; bound it
for _ in $(seq 100); do kill -0 "$legnode_pid" 2>/dev/null || break; sleep 0.1; done
kill "$legnode_pid" 2>/dev/null
wait "$legnode_pid"
legnode_rc=$?
echo "--- hexplorer-legnode (exit $legnode_rc):"
cat "$out/legnode.txt"
echo "--- robot run: exit $robot_rc, $(( (t1 - t0) / 1000000 )) ms wall (bring-up at time scale $scale)"
"$check" --report "$out/robot.json" --log "$out/robot.log" --min-walk 3.9 --expected "$out/robot.expected" || exit 1
[ "$robot_rc" -eq 0 ] || { echo "FAIL: hexplorer-robot exited with $robot_rc"; exit 1; }
[ "$legnode_rc" -eq 0 ] || { echo "FAIL: hexplorer-legnode exited with $legnode_rc (a leg faulted, or it had to be killed)"; exit 1; }
echo "PASS: the robot walked over $iface and its recording decodes"
