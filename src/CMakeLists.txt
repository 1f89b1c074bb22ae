# The core parts, the robot description and the plant backend (always built), then the
# optional CAN and plot parts.
add_subdirectory(kinematics)
add_subdirectory(gait)
# hexplorer::hal — the hardware abstraction the controllers run on (header-only).
hexplorer_add_part(hal)
target_link_libraries(hexplorer_hal INTERFACE hexplorer::kinematics)
# hexplorer::control — control laws, leg and brain nodes, transport, runtime (header-only).
hexplorer_add_part(control)
target_link_libraries(hexplorer_control INTERFACE hexplorer::gait hexplorer::hal hexplorer::kinematics)
add_subdirectory(description)
add_subdirectory(plant)
add_subdirectory(cli)
if(HEXPLORER_WITH_CAN)
  add_subdirectory(can)
endif()
if(HEXPLORER_WITH_PLOT)
  add_subdirectory(plot)
endif()
