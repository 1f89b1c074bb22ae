# tests for control (include/hexplorer/control/) are registered here
hexplorer_test(test_feedforward_map SOURCES test_feedforward_map.cpp LABELS unit)
hexplorer_test(test_velocity_pi SOURCES test_velocity_pi.cpp LABELS unit)
hexplorer_test(test_velocity_estimator SOURCES test_velocity_estimator.cpp LABELS unit)
hexplorer_test(test_position_pi SOURCES test_position_pi.cpp LABELS unit)
hexplorer_test(test_encoder_watch SOURCES test_encoder_watch.cpp LABELS unit)
hexplorer_test(test_body_height SOURCES test_body_height.cpp LABELS unit)
hexplorer_test(test_ground_search SOURCES test_ground_search.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit)
hexplorer_test(test_lift_hold SOURCES test_lift_hold.cpp LABELS unit)
hexplorer_test(test_range_guard SOURCES test_range_guard.cpp LABELS unit)
hexplorer_test(test_control_allocations SOURCES test_control_allocations.cpp
  LIBS hexplorer::description hexplorer::gait LABELS unit)
hexplorer_test(test_allocation_counter SOURCES test_allocation_counter.cpp LABELS unit robustness)
hexplorer_test(test_transport SOURCES test_transport.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit)
hexplorer_test(test_leg_node SOURCES test_leg_node.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit)
hexplorer_test(test_leg_node_allocations SOURCES test_leg_node_allocations.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit robustness)
hexplorer_test(test_brain_node SOURCES test_brain_node.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit)
hexplorer_test(test_fault_paths SOURCES test_fault_paths.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit)
hexplorer_test(test_robot_runtime SOURCES test_robot_runtime.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit)
hexplorer_test(test_five_leg_transition SOURCES test_five_leg_transition.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit)
hexplorer_test(test_lift_unload SOURCES test_lift_unload.cpp
  LIBS hexplorer::plant hexplorer::description hexplorer::gait LABELS unit)
