# The live supervisory input (stdin lines, the joystick API, the mailbox), through pipes.
hexplorer_test(test_live_input SOURCES test_live_input.cpp LIBS hexplorer::sim LABELS unit)
# Closed-loop tests of the simulation backends (label: sim).
hexplorer_test(test_command_schedule SOURCES test_command_schedule.cpp LIBS hexplorer::sim LABELS unit robustness)
hexplorer_test(test_walk_metrics SOURCES test_walk_metrics.cpp LIBS hexplorer::sim LABELS unit)
hexplorer_test(test_kinematic_walk SOURCES test_kinematic_walk.cpp LIBS hexplorer::sim hexplorer::description LABELS sim)
hexplorer_test(test_kinematic_five_legs SOURCES test_kinematic_five_legs.cpp LIBS hexplorer::sim hexplorer::description LABELS sim)
hexplorer_test(test_plant_walk SOURCES test_plant_walk.cpp LIBS hexplorer::sim hexplorer::description hexplorer::plot LABELS sim)
if(TARGET hexplorer-sim)
  # The app checks of test_plant_walk run the real binary of this build.
  add_dependencies(test_plant_walk hexplorer-sim)
  target_compile_definitions(test_plant_walk PRIVATE HEXPLORER_SIM_APP="$<TARGET_FILE:hexplorer-sim>")
endif()
# The Bullet backend (sim/bullet/).
find_package(nlohmann_json REQUIRED)
# test_bullet_world reads the URDF's masses itself with tinyxml2, independently of the loader.
find_package(tinyxml2 REQUIRED)
hexplorer_test(test_bullet_world SOURCES test_bullet_world.cpp
               LIBS hexplorer::bullet hexplorer::description tinyxml2::tinyxml2 LABELS sim)
hexplorer_test(test_bullet_walk SOURCES test_bullet_walk.cpp
               LIBS hexplorer::bullet hexplorer::description nlohmann_json::nlohmann_json LABELS sim)
hexplorer_test(test_bullet_commands SOURCES test_bullet_commands.cpp
               LIBS hexplorer::bullet hexplorer::description LABELS sim)
hexplorer_test(test_bullet_loaded_watch SOURCES test_bullet_loaded_watch.cpp
               LIBS hexplorer::bullet hexplorer::description LABELS sim)
hexplorer_test(test_node_five_legs SOURCES test_node_five_legs.cpp
               LIBS hexplorer::bullet hexplorer::sim hexplorer::description LABELS sim)
if(TARGET hexplorer-sim)
  add_dependencies(test_bullet_walk hexplorer-sim)
  target_compile_definitions(test_bullet_walk PRIVATE HEXPLORER_SIM_APP="$<TARGET_FILE:hexplorer-sim>")
endif()
# Counts Bullet's own allocations too, so it includes Bullet's allocator header.
pkg_check_modules(BULLET_FOR_TESTS REQUIRED IMPORTED_TARGET bullet)
hexplorer_test(test_bullet_allocations SOURCES test_bullet_allocations.cpp
               LIBS hexplorer::bullet hexplorer::description PkgConfig::BULLET_FOR_TESTS LABELS sim)
# The standing start against a bring-up, on the plant and on Bullet.
hexplorer_test(test_standing_start SOURCES test_standing_start.cpp LIBS hexplorer::bullet hexplorer::description LABELS sim)
hexplorer_test(test_bullet_grounded SOURCES test_bullet_grounded.cpp LIBS hexplorer::bullet hexplorer::description LABELS sim)
# The world settings where the plant and Bullet apply them.
hexplorer_test(test_sim_world SOURCES test_sim_world.cpp LIBS hexplorer::bullet hexplorer::description LABELS sim)
hexplorer_test(test_bullet_transfer SOURCES test_bullet_transfer.cpp
               LIBS hexplorer::bullet hexplorer::description LABELS sim)
# A run made and driven as the app and the Python package do (backends, hooks, report).
hexplorer_test(test_run SOURCES test_run.cpp
               LIBS hexplorer::bullet hexplorer::description nlohmann_json::nlohmann_json LABELS unit)
# The main job's walk on 32 seeds in the default world and at ±1 % gravity and friction
# (label slow: 160 runs of the app, ≈ 2 s of CPU each; not run by CI).
if(TARGET hexplorer-sim AND TARGET hexplorer::campaign)
  hexplorer_test(test_main_job_walk SOURCES test_main_job_walk.cpp
                 LIBS hexplorer::campaign hexplorer::sim hexplorer::bullet LABELS slow)
  add_dependencies(test_main_job_walk hexplorer-sim)
  target_compile_definitions(test_main_job_walk PRIVATE HEXPLORER_SIM_APP="$<TARGET_FILE:hexplorer-sim>")
endif()
# The heading-change campaign's two schedules whose stops halted at 5 cm/s (two 60 s runs of
# the app, ≈ 4.5 s of CPU each).
if(TARGET hexplorer-sim)
  hexplorer_test(test_bullet_stops SOURCES test_bullet_stops.cpp LIBS nlohmann_json::nlohmann_json LABELS sim)
  add_dependencies(test_bullet_stops hexplorer-sim)
  target_compile_definitions(test_bullet_stops PRIVATE HEXPLORER_SIM_APP="$<TARGET_FILE:hexplorer-sim>")
endif()
hexplorer_test(test_bullet_lift_hold SOURCES test_bullet_lift_hold.cpp
               LIBS hexplorer::bullet hexplorer::description LABELS sim)
# The support feet's slip over a small grid of commands, on the physics defaults.
hexplorer_test(test_bullet_slip SOURCES test_bullet_slip.cpp LIBS hexplorer::bullet hexplorer::description LABELS sim)
