# hexplorer::plant — the plant backend of the HAL (include/hexplorer/io/plant.hpp): motor,
# gearbox, encoder and switch models of the eighteen drives.  No third-party dependency.
add_library(hexplorer_plant plant.cpp)  # SHARED or STATIC per BUILD_SHARED_LIBS
add_library(hexplorer::plant ALIAS hexplorer_plant)
set_target_properties(hexplorer_plant PROPERTIES
  EXPORT_NAME plant
  OUTPUT_NAME hexplorer_plant
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
hexplorer_warnings(hexplorer_plant)
target_link_libraries(hexplorer_plant PUBLIC hexplorer::hexplorer)

install(TARGETS hexplorer_plant EXPORT hexplorerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
