# hexplorer::kinematics — leg kinematics and workspaces (header-only, real-time), and the
# non-real-time workspace construction (workspace_builder.cpp).
hexplorer_add_part(kinematics SOURCES workspace_builder.cpp)
target_link_libraries(hexplorer_kinematics PUBLIC Eigen3::Eigen)
hexplorer_part_dependencies(kinematics PUBLIC "find_dependency(Eigen3 3.3 NO_MODULE)")
