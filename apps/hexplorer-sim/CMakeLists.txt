# hexplorer-sim: the headless walking simulation → telemetry, report, plots.
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
add_executable(hexplorer-sim main.cpp)
hexplorer_warnings(hexplorer-sim)
target_link_libraries(hexplorer-sim PRIVATE hexplorer::sim hexplorer::bullet_sim hexplorer::render hexplorer::urdf hexplorer::gait
                      CLI11::CLI11 fmt::fmt)
target_compile_definitions(hexplorer-sim PRIVATE
  HEXPLORER_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/hexplorer.urdf")
install(TARGETS hexplorer-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
