# hexplorer::sim — the Simulation interface and the simulations that need no physics engine
# (kinematic, plant), the backends by name and the run the apps and bindings share, halts
# and fault injection, the brain's command input (schedule, live
# input), telemetry CSV, report JSON, walk metrics and the walk's plots.  fmt and
# nlohmann-json stay PRIVATE: no public header includes them.
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
hexplorer_add_part(sim SOURCES command_schedule.cpp command_limits.cpp kinematic_simulation.cpp kinematic_degraded.cpp telemetry.cpp walk_metrics.cpp
                   simulation.cpp halt.cpp fault_injection.cpp live_input.cpp
                   gait_plots.cpp plant_simulation.cpp node_degraded.cpp world.cpp standing_start.cpp backends.cpp run.cpp)
target_link_libraries(hexplorer_sim PUBLIC hexplorer::hexplorer hexplorer::gait hexplorer::plant hexplorer::control hexplorer::cli
  PRIVATE hexplorer::plot fmt::fmt nlohmann_json::nlohmann_json)
hexplorer_part_dependencies(sim PRIVATE "find_dependency(fmt)" "find_dependency(nlohmann_json)")
if(HEXPLORER_WITH_RENDER)
  add_subdirectory(render)
endif()
if(HEXPLORER_WITH_BULLET)
  add_subdirectory(bullet)
endif()
