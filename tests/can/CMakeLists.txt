# tests for the CAN protocol (include/hexplorer/can/, src/can/, can/hexplorer.dbc)
hexplorer_test(test_can_codec SOURCES test_can_codec.cpp LABELS unit)
hexplorer_test(test_candump_log SOURCES test_candump_log.cpp LIBS hexplorer::can LABELS unit)

# A real client checks the protocol: can_capture writes a candump log of our own frames and
# what our decoder reads from them; check_with_cantools.py decodes the log with Python
# cantools (installed from PyPI into its own virtualenv) and our DBC and compares, and checks
# the DBC's cycle times against the protocol's (can_capture writes those from protocol.hpp).
add_executable(can_capture can_capture.cpp)
hexplorer_warnings(can_capture)
target_link_libraries(can_capture PRIVATE hexplorer::hexplorer hexplorer::can)
set(_capture ${CMAKE_CURRENT_BINARY_DIR}/capture.log)
set(_expected ${CMAKE_CURRENT_BINARY_DIR}/capture.expected)
set(_cycles ${CMAKE_CURRENT_BINARY_DIR}/capture.cycles)
add_test(NAME CanCaptureWrite COMMAND can_capture ${_capture} ${_expected} ${_cycles})
set_tests_properties(CanCaptureWrite PROPERTIES LABELS can FIXTURES_SETUP can_capture)

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME CanDbcCantoolsCrossCheck
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_with_cantools.py
      --dbc ${PROJECT_SOURCE_DIR}/can/hexplorer.dbc --log ${_capture} --expected ${_expected}
      --cycle-times ${_cycles} --venv ${CMAKE_CURRENT_BINARY_DIR}/cantools-venv)
else()
  # never a silent skip: without Python the cross-check fails with a reason
  add_test(NAME CanDbcCantoolsCrossCheck
    COMMAND ${CMAKE_COMMAND} -E echo "FAIL: no Python 3 interpreter found for the cantools check")
  set_tests_properties(CanDbcCantoolsCrossCheck PROPERTIES WILL_FAIL TRUE)
endif()
set_tests_properties(CanDbcCantoolsCrossCheck PROPERTIES
  LABELS can FIXTURES_REQUIRED can_capture TIMEOUT 600)

# hexplorer::can on a real kernel CAN bus.  This development kernel has no AF_CAN, so
# SocketCanBusInVm runs the whole suite inside a qemu TCG guest booting Debian's kernel with
# vcan0/vcan1 (tests/can/vm/run-in-vm.sh; it fails, naming the packages, when qemu, the
# kernel or busybox-static are missing).  SocketCanHost runs the suites that need no bus here.
# One ctest test per binary (no gtest_discover_tests): each would boot its own VM.
add_executable(test_socketcan_bus test_socketcan_bus.cpp)
hexplorer_warnings(test_socketcan_bus)
target_link_libraries(test_socketcan_bus PRIVATE hexplorer::can GTest::gtest_main)
target_include_directories(test_socketcan_bus PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_options(test_socketcan_bus PRIVATE -Wno-mismatched-new-delete)  # as hexplorer_test()
add_test(NAME SocketCanHost
  COMMAND test_socketcan_bus --gtest_filter=SocketCanOpen.*:SocketCanErrorFrame.*)
set_tests_properties(SocketCanHost PROPERTIES LABELS "unit;can" TIMEOUT 60)
add_dependencies(hexplorer_unit_tests test_socketcan_bus)
add_test(NAME SocketCanBusInVm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh --state-dir ${CMAKE_BINARY_DIR}/can-vm --timeout 150
    -- $<TARGET_FILE:test_socketcan_bus>)
set_tests_properties(SocketCanBusInVm PROPERTIES LABELS can TIMEOUT 180)
# The fixture itself: the guest command's exit status and output come back (qemu's own
# status would be 0), and missing prerequisites fail with the install command, not a skip.
add_test(NAME CanVmReportsGuestExitStatus
  COMMAND bash -c "out=$(\"$0\" --state-dir \"$1\" --timeout 120 -- sh -c 'echo guest-output; exit 7' 2>&1); rc=$?; echo \"$out\"; echo \"exit status $rc\"; [ $rc -eq 7 ] && grep -qx guest-output <<<\"$out\""
    ${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh ${CMAKE_BINARY_DIR}/can-vm)
set_tests_properties(CanVmReportsGuestExitStatus PROPERTIES LABELS can TIMEOUT 180)
add_test(NAME CanVmMissingQemuFails
  COMMAND bash -c "out=$(HEXPLORER_VM_QEMU=hexplorer-no-such-qemu \"$0\" --state-dir \"$1\" -- true 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 1 ] && grep -qF 'FAIL: run-in-vm: hexplorer-no-such-qemu not found; install them with: apt-get install qemu-system-x86 linux-image-amd64 busybox-static' <<<\"$out\""
    ${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh ${CMAKE_BINARY_DIR}/can-vm)
set_tests_properties(CanVmMissingQemuFails PROPERTIES LABELS can TIMEOUT 60)
# Native mode, where the kernel has the test bus itself: inside the guest (which has it),
# run-in-vm.sh must run the suite directly instead of booting another VM.
add_test(NAME CanVmNativeModeWhereTheKernelHasTheBus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh --state-dir ${CMAKE_BINARY_DIR}/can-vm --timeout 120 --
    bash -c "out=$(HEXPLORER_CAN_NATIVE=1 \"$0\" --state-dir \"$HEXPLORER_VM_OUT/state\" -- \"$1\" --gtest_filter=SocketCanBus.SendReceiveRoundTrip:SocketCanBus.OpenErrorsOnARealCanKernel 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 0 ] && grep -q 'ran natively' <<<\"$out\""
    ${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh $<TARGET_FILE:test_socketcan_bus>)
set_tests_properties(CanVmNativeModeWhereTheKernelHasTheBus PROPERTIES LABELS can TIMEOUT 180)

# Tests of the robot on the bus: one executable, the `host_filter` part of it anywhere (labels
# unit and can), all of it (or `vm_filter`) in the VM on vcan0 (label can).
function(hexplorer_bus_test name host_test host_filter vm_test vm_filter vm_timeout)
  add_executable(${name} ${name}.cpp)
  hexplorer_warnings(${name})
  target_link_libraries(${name} PRIVATE hexplorer::can hexplorer::plant hexplorer::description hexplorer::gait
    GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/control ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_options(${name} PRIVATE -Wno-mismatched-new-delete)  # as hexplorer_test()
  target_compile_definitions(${name} PRIVATE HEXPLORER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${host_test} COMMAND ${name} --gtest_filter=${host_filter})
  set_tests_properties(${host_test} PROPERTIES LABELS "unit;can" TIMEOUT 300)
  add_dependencies(hexplorer_unit_tests ${name})
  add_test(NAME ${vm_test}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh --state-dir ${CMAKE_BINARY_DIR}/can-vm --timeout ${vm_timeout}
      -- $<TARGET_FILE:${name}> --gtest_filter=${vm_filter})
  math(EXPR _t "${vm_timeout} + 50")
  set_tests_properties(${vm_test} PROPERTIES LABELS can TIMEOUT ${_t})
endfunction()

# control::Transport over SocketCAN: every message across the bus, and the robot (brain and
# six leg nodes on the plant) homing, standing and walking over real frames, in the VM.
hexplorer_bus_test(test_socketcan_transport SocketCanTransportHost "SocketCanTransportUnwrap.*"
                   SocketCanTransportInVm "*" 150)
# The HAL backend over CAN (remote leg I/O): the robot over an in-memory bus anywhere, and
# over vcan0 in the VM.
hexplorer_bus_test(test_can_leg_io CanLegIoLoopback "CanLegIoLoopback.*" CanLegIoInVm "CanLegIoVcan.*" 400)

# The distributed robot as separate processes on the bus: hexplorer-legnode and
# hexplorer-robot walk a scripted input in the VM; robot_run_check judges the report and
# the candump recording.  The bring-up (≈ 2 min of homing six legs) runs at time scale 4
# (≈ 32 s); from READY on both run in real time, so the walk meets the brain's real
# deadlines (at scale 3–5 throughout, TCG's slow gait steps made a few estimates late).
if(TARGET hexplorer-robot AND TARGET hexplorer-legnode)
  find_package(nlohmann_json REQUIRED)
  add_executable(robot_run_check robot_run_check.cpp)
  hexplorer_warnings(robot_run_check)
  target_link_libraries(robot_run_check PRIVATE hexplorer::can nlohmann_json::nlohmann_json)
  set(_robot_log ${CMAKE_CURRENT_BINARY_DIR}/robot_walk.log)
  set(_robot_expected ${CMAKE_CURRENT_BINARY_DIR}/robot_walk.expected)
  add_test(NAME CanRobotAndLegBoardsInVm
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh --state-dir ${CMAKE_BINARY_DIR}/can-vm --timeout 170
      --export robot.log=${_robot_log} --export robot.expected=${_robot_expected}
      -- ${CMAKE_CURRENT_SOURCE_DIR}/robot_over_can.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} vcan0 4)
  set_tests_properties(CanRobotAndLegBoardsInVm PROPERTIES LABELS can TIMEOUT 200 FIXTURES_SETUP can_robot_capture)
  # the live capture through a real client too: cantools + the DBC against our decoder
  if(Python3_Interpreter_FOUND)
    add_test(NAME CanRobotCaptureCantoolsCrossCheck
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_with_cantools.py --allow-missing
        --dbc ${PROJECT_SOURCE_DIR}/can/hexplorer.dbc --log ${_robot_log} --expected ${_robot_expected}
        --venv ${CMAKE_CURRENT_BINARY_DIR}/cantools-venv)
    set_tests_properties(CanRobotCaptureCantoolsCrossCheck PROPERTIES LABELS can TIMEOUT 600
      FIXTURES_REQUIRED can_robot_capture)
  endif()
  # bus-off, reported by the controller, halts the robot with that reason
  add_executable(can_send_error_frame can_send_error_frame.cpp)
  hexplorer_warnings(can_send_error_frame)
  add_test(NAME CanRobotHaltsOnBusOffInVm
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh --state-dir ${CMAKE_BINARY_DIR}/can-vm --timeout 120
      -- ${CMAKE_CURRENT_SOURCE_DIR}/robot_bus_off.sh ${CMAKE_BINARY_DIR} vcan0)
  set_tests_properties(CanRobotHaltsOnBusOffInVm PROPERTIES LABELS can TIMEOUT 180)
  # SIGINT, SIGTERM and a second signal: the robot halts the legs and closes its outputs whole
  # (or, on the second, removes them), exit 128 + the signal; the leg boards stop the same way
  add_test(NAME CanRobotAndLegBoardsFollowTheSignalRuleInVm
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh --state-dir ${CMAKE_BINARY_DIR}/can-vm --timeout 120
      -- ${CMAKE_CURRENT_SOURCE_DIR}/robot_signals.sh ${CMAKE_BINARY_DIR} vcan0)
  set_tests_properties(CanRobotAndLegBoardsFollowTheSignalRuleInVm PROPERTIES LABELS "can;robustness" TIMEOUT 180)
  # a missing interface is a clear error naming it, before any real-time set-up
  add_test(NAME CanRobotMissingInterface COMMAND hexplorer-robot --can hxnope0 --duration 1 --no-rt)
  add_test(NAME CanLegnodeMissingInterface COMMAND hexplorer-legnode --can hxnope0 --no-rt)
  set_tests_properties(CanRobotMissingInterface PROPERTIES LABELS "unit;can"
    PASS_REGULAR_EXPRESSION "^hexplorer-robot: hxnope0: no such network interface")
  set_tests_properties(CanLegnodeMissingInterface PROPERTIES LABELS "unit;can"
    PASS_REGULAR_EXPRESSION "^hexplorer-legnode: hxnope0: no such network interface")
  # --ready-fd (the tests' start-up handshake) must name a descriptor the process was given
  add_test(NAME CanRobotReadyFdNotOpen COMMAND hexplorer-robot --can vcan0 --duration 1 --ready-fd 1000 --no-rt)
  add_test(NAME CanLegnodeReadyFdNotOpen COMMAND hexplorer-legnode --can vcan0 --ready-fd 1000 --no-rt)
  set_tests_properties(CanRobotReadyFdNotOpen PROPERTIES LABELS "unit;can"
    PASS_REGULAR_EXPRESSION "^hexplorer-robot: --ready-fd 1000: Bad file descriptor")
  set_tests_properties(CanLegnodeReadyFdNotOpen PROPERTIES LABELS "unit;can"
    PASS_REGULAR_EXPRESSION "^hexplorer-legnode: --ready-fd 1000: Bad file descriptor")
  add_test(NAME CanRobotMissingJoystick COMMAND hexplorer-robot --can vcan0 --joystick /dev/input/hexplorer-no-js --no-rt)
  set_tests_properties(CanRobotMissingJoystick PROPERTIES LABELS "unit;can"
    PASS_REGULAR_EXPRESSION "^hexplorer-robot: /dev/input/hexplorer-no-js: cannot open: No such file or directory")
  add_test(NAME CanRobotCommandsExcludeLiveInput
    COMMAND hexplorer-robot --can vcan0 --stdin --commands ${CMAKE_CURRENT_SOURCE_DIR}/data/robot_walk.csv)
  set_tests_properties(CanRobotCommandsExcludeLiveInput PROPERTIES LABELS "unit;can"
    PASS_REGULAR_EXPRESSION "--commands and live input \\(--stdin, --joystick\\) exclude each other")
endif()
