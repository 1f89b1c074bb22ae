# hexplorer::urdf — the robot-description loader (include/hexplorer/io/robot_description.hpp).
# urdfdom reads the standard URDF, tinyxml2 the <hexplorer:mechanism> extension; both stay
# PRIVATE: the public header names neither.
find_package(urdfdom REQUIRED)  # no version file on Debian 12 (3.0.1)
find_package(tinyxml2 REQUIRED)

hexplorer_add_library(urdf robot_description.cpp)
target_link_libraries(hexplorer_urdf
  PUBLIC hexplorer::hexplorer
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2)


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
