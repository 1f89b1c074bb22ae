# hexplorer-kinematics: a leg's kinematics at the home pose, its workspace, and the
# pictures of docs/geometry.md.
find_package(CLI11 CONFIG REQUIRED)
add_executable(hexplorer-kinematics main.cpp)
hexplorer_warnings(hexplorer-kinematics)
target_link_libraries(hexplorer-kinematics PRIVATE hexplorer::kinematics hexplorer::plot hexplorer::cli
                      CLI11::CLI11)
target_compile_definitions(hexplorer-kinematics PRIVATE
  HEXPLORER_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/hexplorer.urdf")
target_link_libraries(hexplorer-kinematics PRIVATE hexplorer::description)
install(TARGETS hexplorer-kinematics RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
