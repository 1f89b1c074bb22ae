# The minimal installation's consumer: the core, the robot description and the plant
# backend, as a robot binary's CMakeLists names them.
cmake_minimum_required(VERSION 3.25)
project(hexplorer_minimal_consumer LANGUAGES CXX)
find_package(hexplorer CONFIG REQUIRED COMPONENTS hexplorer description plant)
add_executable(leg_node_on_plant main.cpp)
target_link_libraries(leg_node_on_plant PRIVATE hexplorer::hexplorer hexplorer::description hexplorer::plant)
