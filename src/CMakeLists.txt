# Compiled parts; each adds one exported target.
add_subdirectory(kinematics)
add_subdirectory(plot)
add_subdirectory(hal)
add_subdirectory(gait)
add_subdirectory(control)
add_subdirectory(can)
