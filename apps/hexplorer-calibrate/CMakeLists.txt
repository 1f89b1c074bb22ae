# hexplorer-calibrate: feed-forward PWM maps and leg geometry from robot logs (docs/calibration.md).
find_package(CLI11 CONFIG REQUIRED)
add_executable(hexplorer-calibrate main.cpp)
hexplorer_warnings(hexplorer-calibrate)
target_include_directories(hexplorer-calibrate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(hexplorer-calibrate PRIVATE hexplorer::calib hexplorer::description hexplorer::control hexplorer::cli CLI11::CLI11)
target_compile_definitions(hexplorer-calibrate PRIVATE
  HEXPLORER_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/hexplorer.urdf")
install(TARGETS hexplorer-calibrate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
