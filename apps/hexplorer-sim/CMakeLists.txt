# hexplorer-sim: the headless walking simulation → telemetry, report, plots.
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
add_executable(hexplorer-sim main.cpp run_options.cpp record_log.cpp)
hexplorer_warnings(hexplorer-sim)
target_link_libraries(hexplorer-sim PRIVATE hexplorer::sim hexplorer::bullet hexplorer::render hexplorer::description hexplorer::gait hexplorer::calib hexplorer::plant hexplorer::cli
                      CLI11::CLI11 fmt::fmt)
target_compile_definitions(hexplorer-sim PRIVATE
  HEXPLORER_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/hexplorer.urdf")
install(TARGETS hexplorer-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
