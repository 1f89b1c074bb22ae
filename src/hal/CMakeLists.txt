# hexplorer::urdf — the robot-description loader (include/hexplorer/io/robot_description.hpp).
# urdfdom reads the standard URDF, tinyxml2 the <hexplorer:mechanism> extension; both stay
# PRIVATE: the public header names neither.
find_package(urdfdom REQUIRED)  # no version file on Debian 12 (3.0.1)
find_package(tinyxml2 REQUIRED)

add_library(hexplorer_urdf robot_description.cpp)  # SHARED or STATIC per BUILD_SHARED_LIBS
add_library(hexplorer::urdf ALIAS hexplorer_urdf)
set_target_properties(hexplorer_urdf PROPERTIES
  EXPORT_NAME urdf
  OUTPUT_NAME hexplorer_urdf
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
hexplorer_warnings(hexplorer_urdf)
target_link_libraries(hexplorer_urdf
  PUBLIC hexplorer::hexplorer
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2)

install(TARGETS hexplorer_urdf EXPORT hexplorerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# hexplorerConfig.cmake includes this file when present: a static hexplorer_urdf carries
# $<LINK_ONLY:...> references to urdfdom and tinyxml2 that consumers must be able to find.
file(WRITE ${PROJECT_BINARY_DIR}/hexplorerUrdfDeps.cmake
"include(CMakeFindDependencyMacro)
find_dependency(urdfdom)
find_dependency(tinyxml2)
")
install(FILES ${PROJECT_BINARY_DIR}/hexplorerUrdfDeps.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexplorer)
add_subdirectory(plant)
