# hexplorer::sim — simulation backends (kinematic now; Bullet next), telemetry, reports, plots.
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
hexplorer_add_library(sim command_schedule.cpp kinematic_simulation.cpp telemetry.cpp walk_metrics.cpp gait_plots.cpp plant_simulation.cpp)
target_include_directories(hexplorer_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hexplorer/sim>)
target_link_libraries(hexplorer_sim PUBLIC hexplorer::hexplorer hexplorer::gait hexplorer::plant hexplorer::control
  PRIVATE hexplorer::plot hexplorer::kinematics fmt::fmt nlohmann_json::nlohmann_json)
install(FILES body_motion.hpp command_schedule.hpp kinematic_simulation.hpp telemetry.hpp
              walk_metrics.hpp gait_plots.hpp plant_simulation.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hexplorer/sim)
add_subdirectory(render)
add_subdirectory(bullet)
