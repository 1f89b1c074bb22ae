# The apps run as a user runs them — hexplorer-sim, hexplorer-kinematics, hexplorer-tables as
# child processes of this build: signals, output files, numeric options (label robustness;
# sim too, as they run simulations).  The videos are read back with libavformat/libavcodec.
if(NOT HEXPLORER_BUILD_APPS)
  return()
endif()
find_package(nlohmann_json REQUIRED)
pkg_check_modules(APPS_TEST_FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
set(app_tests test_sim_app_signals test_app_outputs test_app_options)
hexplorer_test(test_sim_app_signals SOURCES test_sim_app_signals.cpp
  LIBS nlohmann_json::nlohmann_json PkgConfig::APPS_TEST_FFMPEG LABELS sim robustness)
hexplorer_test(test_app_outputs SOURCES test_app_outputs.cpp
  LIBS nlohmann_json::nlohmann_json PkgConfig::APPS_TEST_FFMPEG LABELS sim robustness)
hexplorer_test(test_app_options SOURCES test_app_options.cpp LIBS nlohmann_json::nlohmann_json LABELS sim robustness)
foreach(t IN LISTS app_tests)
  add_dependencies(${t} hexplorer-sim hexplorer-kinematics hexplorer-tables)
  target_compile_definitions(${t} PRIVATE HEXPLORER_SIM_APP="$<TARGET_FILE:hexplorer-sim>"
    HEXPLORER_KINEMATICS_APP="$<TARGET_FILE:hexplorer-kinematics>" HEXPLORER_TABLES_APP="$<TARGET_FILE:hexplorer-tables>")
endforeach()
# hexplorer-robot, hexplorer-legnode (stopped at --check, before the bus) and
# hexplorer-calibrate: their numeric options and output paths, in ≈ 9 s of child processes.
hexplorer_test(test_bus_app_options SOURCES test_bus_app_options.cpp LABELS unit robustness)
add_dependencies(test_bus_app_options hexplorer-robot hexplorer-legnode hexplorer-calibrate)
target_compile_definitions(test_bus_app_options PRIVATE HEXPLORER_ROBOT_APP="$<TARGET_FILE:hexplorer-robot>"
  HEXPLORER_LEGNODE_APP="$<TARGET_FILE:hexplorer-legnode>" HEXPLORER_CALIBRATE_APP="$<TARGET_FILE:hexplorer-calibrate>")
hexplorer_test(test_calibrate_app_signals SOURCES test_calibrate_app_signals.cpp LABELS unit robustness)
add_dependencies(test_calibrate_app_signals hexplorer-calibrate)
target_compile_definitions(test_calibrate_app_signals PRIVATE HEXPLORER_CALIBRATE_APP="$<TARGET_FILE:hexplorer-calibrate>")
