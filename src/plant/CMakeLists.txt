# hexplorer::plant — the plant backend of the HAL: motor, gearbox, encoder and switch models
# of the eighteen drives.  No third-party dependency.
hexplorer_add_part(plant SOURCES plant.cpp)
target_link_libraries(hexplorer_plant PUBLIC hexplorer::hal hexplorer::control hexplorer::kinematics)
