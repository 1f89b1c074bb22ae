# hexplorer::calib — Ceres fits of the feed-forward PWM→velocity maps and of the leg
# geometry (R1..R7, encoder zero offsets) from robot logs (include/hexplorer/io/calib_*.hpp,
# docs/calibration.md).  Ceres stays PRIVATE: the public headers name no Ceres type; the
# ceres::Jet customization of the header-only kinematics (value_of) lives in calib/jet.hpp.
find_package(Ceres REQUIRED)  # Debian 12: 2.1.0 (METIS/TBB "not found" lines are harmless)

hexplorer_add_library(calib logs.cpp geometry_fit.cpp pwm_fit.cpp report.cpp record.cpp)
target_link_libraries(hexplorer_calib
  PUBLIC hexplorer::hexplorer hexplorer::control
  PRIVATE Ceres::ceres hexplorer::plot hexplorer::can hexplorer::plant)


# For a static hexplorer_calib, consumers need Ceres as well.  (hexplorerConfig.cmake.in
# includes only the Urdf and Control deps files today; see docs/calibration.md.)
file(WRITE ${PROJECT_BINARY_DIR}/hexplorerCalibDeps.cmake
"include(CMakeFindDependencyMacro)
find_dependency(Ceres)
")
install(FILES ${PROJECT_BINARY_DIR}/hexplorerCalibDeps.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexplorer)
