# hexplorer::kinematics — non-real-time kinematics helpers (workspace construction).
hexplorer_add_library(kinematics workspace_builder.cpp)
target_link_libraries(hexplorer_kinematics PUBLIC hexplorer::hexplorer)
