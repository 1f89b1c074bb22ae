hexplorer_add_library(gait gait_builder.cpp)
target_link_libraries(hexplorer_gait PUBLIC hexplorer::hexplorer PRIVATE hexplorer::kinematics)
