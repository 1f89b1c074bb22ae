# hexplorer::calib — Ceres fits of the feed-forward PWM→velocity maps and of the leg
# geometry (R1..R7, encoder zero offsets) from robot logs, the log readers and recorders,
# and the feed-forward map file (YAML) the fits write (docs/calibration.md).  Ceres and
# yaml-cpp stay PRIVATE: the public headers name no Ceres or YAML type; the ceres::Jet
# customization of the header-only kinematics (value_of) lives in calib/jet.hpp.
find_package(Ceres REQUIRED)     # Debian 12: 2.1.0 (METIS/TBB "not found" lines are harmless)
find_package(yaml-cpp REQUIRED)  # Debian 12: 0.7, imported target yaml-cpp
hexplorer_add_part(calib SOURCES logs.cpp geometry_fit.cpp pwm_fit.cpp report.cpp record.cpp feedforward_file.cpp)
target_link_libraries(hexplorer_calib
  PUBLIC hexplorer::hexplorer hexplorer::control
  PRIVATE Ceres::ceres yaml-cpp hexplorer::plot hexplorer::can hexplorer::plant)
hexplorer_part_dependencies(calib PRIVATE "find_dependency(Ceres)" "find_dependency(yaml-cpp)")
