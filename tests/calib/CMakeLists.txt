# tests for calib/ (include/hexplorer/calib/) and hexplorer-calibrate; label calib
hexplorer_test(test_calib_logs SOURCES test_calib_logs.cpp LIBS hexplorer::calib LABELS calib)
hexplorer_test(test_calib_geometry SOURCES test_calib_geometry.cpp
  LIBS hexplorer::calib hexplorer::description hexplorer::plant LABELS calib)
hexplorer_test(test_calib_pwm SOURCES test_calib_pwm.cpp
  LIBS hexplorer::calib hexplorer::plant hexplorer::description hexplorer::control LABELS calib)
hexplorer_test(test_calib_roundtrip SOURCES test_calib_roundtrip.cpp
  LIBS hexplorer::calib hexplorer::plant hexplorer::description hexplorer::control LABELS calib)
# The logs a careless user gives (a fit that does not fit, an impossible encoder step, a knot
# without data, a log above the ceiling): label robustness as well.
hexplorer_test(test_calib_log_robustness SOURCES test_calib_log_robustness.cpp
  LIBS hexplorer::calib hexplorer::description LABELS calib robustness)
hexplorer_test(test_calib_geometry_acceptance SOURCES test_calib_geometry_acceptance.cpp
  LIBS hexplorer::calib hexplorer::description hexplorer::plant LABELS calib robustness)
hexplorer_test(test_calib_pwm_acceptance SOURCES test_calib_pwm_acceptance.cpp
  LIBS hexplorer::calib hexplorer::plant hexplorer::description hexplorer::control LABELS calib robustness)
if(HEXPLORER_BUILD_APPS)
  foreach(t IN ITEMS test_calibrate_app test_calibrate_app_robustness)
    set(labels calib)
    if(t STREQUAL "test_calibrate_app_robustness")
      set(labels calib robustness)
    endif()
    hexplorer_test(${t} SOURCES ${t}.cpp
      LIBS hexplorer::calib hexplorer::plant hexplorer::description hexplorer::control LABELS ${labels})
    target_compile_definitions(${t} PRIVATE
      HEXPLORER_CALIBRATE_EXE="$<TARGET_FILE:hexplorer-calibrate>" HEXPLORER_SIM_EXE="$<TARGET_FILE:hexplorer-sim>")
    add_dependencies(${t} hexplorer-calibrate hexplorer-sim)
  endforeach()
endif()
hexplorer_test(test_feedforward_file SOURCES test_feedforward_file.cpp LIBS hexplorer::calib LABELS unit)
