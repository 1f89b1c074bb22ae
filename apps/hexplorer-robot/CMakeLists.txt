# hexplorer-robot: the brain as the robot binary, over SocketCAN (--can IFACE).
find_package(Threads REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(hexplorer-robot main.cpp)
hexplorer_warnings(hexplorer-robot)
target_include_directories(hexplorer-robot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(hexplorer-robot PRIVATE hexplorer::can hexplorer::sim hexplorer::description hexplorer::gait hexplorer::cli
                      CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(hexplorer-robot PRIVATE
  HEXPLORER_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/hexplorer.urdf")
install(TARGETS hexplorer-robot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
