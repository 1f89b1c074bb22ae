#!/usr/bin/env bash
# Bus-off halts the robot with the reason: hexplorer-robot runs alone on IFACE (homing,
# nobody answers), a bus-off error frame arrives as a controller would report it, and the
# robot must halt at once — its report names the bus-off, its recording holds the halt
# (MODE_CHANGE request 2) it broadcast, and it exits with 1 (not walked).
#
#   robot_bus_off.sh BUILD_DIR IFACE
#
# The frame goes out once the robot says it is on the bus (--ready-fd: its sockets bound
# and filtered), then half a second of homing later; a frame sent before its socket exists
# reaches nobody, so no sleep may stand in for that.
set -u
build=$1 iface=$2
out=${HEXPLORER_VM_OUT:-$(mktemp -d)}
ready=$(mktemp -d)/robot.ready
mkfifo "$ready"
"$build/apps/hexplorer-robot/hexplorer-robot" --can "$iface" --duration 4 --bring-up-timeout 20 \
  --record "$out/bus_off.log" --report "$out/bus_off.json" --ready-fd 3 3>"$ready" >"$out/robot.txt" 2>&1 &
robot_pid=$!
if ! read -r said <"$ready" || [ "$said" != ready ]; then  # end-of-file: it exited first
  wait "$robot_pid"
  echo "FAIL: hexplorer-robot exited ($?) before it was on the bus:"; cat "$out/robot.txt"; exit 1
fi
rm -rf "${ready%/*}"
sleep 0.5
"$build/tests/can/can_send_error_frame" "$iface" 40 || exit 1   # CAN_ERR_BUSOFF
t0=$(date +%s%N)
wait "$robot_pid"
robot_rc=$?
echo "--- hexplorer-robot exited $robot_rc, $(( ($(date +%s%N) - t0) / 1000000 )) ms after the bus-off frame:"
cat "$out/robot.txt"
grep '"halt_reason"' "$out/bus_off.json"
fail=0
[ "$robot_rc" -eq 1 ] || { echo "FAIL: expected exit status 1"; fail=1; }
grep -q '"halt_reason": "bus-off: bus-off (the controller stopped transmitting)"' "$out/bus_off.json" ||
  { echo "FAIL: the report does not name the bus-off"; fail=1; }
grep -q '"halted_by_fault": true' "$out/bus_off.json" || { echo "FAIL: not reported as a fault halt"; fail=1; }
grep -q '"bus_state": "bus-off"' "$out/bus_off.json" || { echo "FAIL: bus state not bus-off"; fail=1; }
grep -q " 030#02" "$out/bus_off.log" || { echo "FAIL: no halt (MODE_CHANGE 030#02..) on the bus"; fail=1; }
[ $fail -eq 0 ] && echo "PASS: bus-off halted the robot with the reason"
exit $fail
