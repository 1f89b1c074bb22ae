# hexplorer::gait — the wave gait (header-only, real-time) and its model builder
# (gait_builder.cpp, not real-time).
hexplorer_add_part(gait SOURCES gait_builder.cpp five_leg_models.cpp)
target_link_libraries(hexplorer_gait PUBLIC hexplorer::kinematics)
