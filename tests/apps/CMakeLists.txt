# The apps run as a user runs them — hexplorer-sim, hexplorer-kinematics, hexplorer-tables as
# child processes of this build: signals, output files, numeric options (label robustness;
# sim too, as they run simulations).  The videos are read back with libavformat/libavcodec.
if(NOT HEXPLORER_BUILD_APPS)
  return()
endif()
find_package(nlohmann_json REQUIRED)
pkg_check_modules(APPS_TEST_FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
set(app_tests test_sim_app_signals test_app_outputs test_app_options test_sim_world_options)
hexplorer_test(test_sim_app_signals SOURCES test_sim_app_signals.cpp
  LIBS nlohmann_json::nlohmann_json PkgConfig::APPS_TEST_FFMPEG LABELS sim robustness)
hexplorer_test(test_app_outputs SOURCES test_app_outputs.cpp
  LIBS nlohmann_json::nlohmann_json PkgConfig::APPS_TEST_FFMPEG LABELS sim robustness)
hexplorer_test(test_app_options SOURCES test_app_options.cpp LIBS nlohmann_json::nlohmann_json LABELS sim robustness)
hexplorer_test(test_sim_world_options SOURCES test_sim_world_options.cpp LIBS nlohmann_json::nlohmann_json
  LABELS sim robustness)
foreach(t IN LISTS app_tests)
  add_dependencies(${t} hexplorer-sim hexplorer-kinematics hexplorer-tables)
  target_compile_definitions(${t} PRIVATE HEXPLORER_SIM_APP="$<TARGET_FILE:hexplorer-sim>"
    HEXPLORER_KINEMATICS_APP="$<TARGET_FILE:hexplorer-kinematics>" HEXPLORER_TABLES_APP="$<TARGET_FILE:hexplorer-tables>")
endforeach()
