#!/usr/bin/env bash
# The signal rule of hexplorer-robot and hexplorer-legnode (cli/stop_signals.hpp) on a real
# CAN bus:
#  - a SIGINT to the robot while it homes: it halts the legs (MODE_CHANGE request 2 on the
#    bus), its recording ends in whole lines, its report says "interrupted_by": "SIGINT",
#    no temporary is left, exit status 130;
#  - two SIGTERMs: the second ends it at once, exit status 143, and the files it was writing
#    are removed (no recording, no report, no temporary);
#  - a SIGTERM to the leg boards: they stop at the next tick, exit status 143.
#
#   robot_signals.sh BUILD_DIR IFACE
set -u
build=$1 iface=$2
out=${HEXPLORER_VM_OUT:-$(mktemp -d)}
robot=$build/apps/hexplorer-robot/hexplorer-robot
legnode=$build/apps/hexplorer-legnode/hexplorer-legnode
fail=0

# start NAME CMD...: runs CMD with --ready-fd 3 in the background (pid in $pid), waits for "ready"
start() {
  local name=$1; shift
  local ready; ready=$(mktemp -d)/ready
  mkfifo "$ready"
  "$@" --ready-fd 3 3>"$ready" >"$out/$name.txt" 2>&1 &
  pid=$!
  if ! read -r said <"$ready" || [ "$said" != ready ]; then
    wait "$pid"; echo "FAIL: $name exited ($?) before it was on the bus:"; cat "$out/$name.txt"; exit 1
  fi
  rm -rf "${ready%/*}"
}
partials() { ls "$out" | grep -c '\.partial$'; }

# 1. One SIGINT: a safe halt, whole outputs, 130.
start robot-sigint "$robot" --can "$iface" --duration 4 --bring-up-timeout 20 --no-rt \
  --record "$out/sigint.log" --report "$out/sigint.json"
sleep 0.5
kill -INT "$pid"
wait "$pid"; rc=$?
echo "--- robot, one SIGINT: exit $rc"; cat "$out/robot-sigint.txt"
[ "$rc" -eq 130 ] || { echo "FAIL: expected exit status 130"; fail=1; }
grep -q '"interrupted": true' "$out/sigint.json" || { echo "FAIL: the report does not say interrupted"; fail=1; }
grep -q '"interrupted_by": "SIGINT"' "$out/sigint.json" || { echo "FAIL: the report does not name SIGINT"; fail=1; }
grep -q " 030#02" "$out/sigint.log" || { echo "FAIL: no halt (MODE_CHANGE 030#02..) on the bus"; fail=1; }
[ "$(tail -c 1 "$out/sigint.log" | od -An -c | tr -d ' ')" = '\n' ] || { echo "FAIL: the recording ends mid-line"; fail=1; }
grep -vqE '^\([0-9]+\.[0-9]{6}\) [a-z0-9]+ [0-9A-F]{3}#[0-9A-F]*$' "$out/sigint.log" &&
  { echo "FAIL: a recording line is not a candump line"; fail=1; }

# 2. Two SIGTERMs: the second ends it at once and removes what it was writing.  The leg
# boards are on the bus, so the robot is homing them (seconds) and does not end by itself
# before the signals: without them its brain halts within about a second and the robot exits
# 0.3 s later, a race with the signals on a loaded host.
start legnode-homing "$legnode" --can "$iface" --no-rt
legnode_pid=$pid
start robot-sigterm2 "$robot" --can "$iface" --duration 4 --bring-up-timeout 20 --no-rt \
  --record "$out/sigterm2.log" --report "$out/sigterm2.json"
sleep 0.1
kill -TERM "$pid"
sleep 0.05   # the first is handled (the halt takes 0.3 s more), so the second does not merge with it
kill -TERM "$pid"
wait "$pid"; rc=$?
kill -TERM "$legnode_pid"; wait "$legnode_pid"
echo "--- robot, two SIGTERMs: exit $rc"; cat "$out/robot-sigterm2.txt"
[ "$rc" -eq 143 ] || { echo "FAIL: expected exit status 143"; fail=1; }
[ -e "$out/sigterm2.log" ] && { echo "FAIL: a recording was left"; fail=1; }
[ -e "$out/sigterm2.json" ] && { echo "FAIL: a report was left"; fail=1; }
[ "$(partials)" -eq 0 ] || { echo "FAIL: a temporary was left: $(ls "$out")"; fail=1; }

# 3. The leg boards: one SIGTERM, 143.
start legnode-sigterm "$legnode" --can "$iface" --no-rt
sleep 0.5
kill -TERM "$pid"
wait "$pid"; rc=$?
echo "--- legnode, one SIGTERM: exit $rc"; cat "$out/legnode-sigterm.txt"
[ "$rc" -eq 143 ] || { echo "FAIL: expected exit status 143"; fail=1; }

[ $fail -eq 0 ] && echo "PASS: the robot and the leg boards follow the signal rule"
exit $fail
