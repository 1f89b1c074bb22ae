# hexplorer::plant — the plant backend of the HAL (include/hexplorer/io/plant.hpp): motor,
# gearbox, encoder and switch models of the eighteen drives.  No third-party dependency.
hexplorer_add_library(plant plant.cpp)
target_link_libraries(hexplorer_plant PUBLIC hexplorer::hexplorer)

