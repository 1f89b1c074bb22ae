# hexplorer-legnode: the six leg boards emulated on the plant backend, over SocketCAN.
find_package(CLI11 CONFIG REQUIRED)
add_executable(hexplorer-legnode main.cpp)
hexplorer_warnings(hexplorer-legnode)
target_include_directories(hexplorer-legnode PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(hexplorer-legnode PRIVATE hexplorer::can hexplorer::plant hexplorer::description hexplorer::gait
                      hexplorer::sim hexplorer::cli
                      CLI11::CLI11)
target_compile_definitions(hexplorer-legnode PRIVATE
  HEXPLORER_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/hexplorer.urdf")
install(TARGETS hexplorer-legnode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
