# hexplorer::bullet_sim — the Bullet physics backend of the simulation (sim/bullet/): a
# btMultiBody of body + six legs driven through the plant's drive models, its HAL backend
# and the BulletSimulation runner.  Bullet 3.24 comes in through pkg-config (Debian's
# BulletConfig.cmake has relative paths and no targets); the imported target makes its
# headers SYSTEM.  Bullet stays PRIVATE: no public header here includes it.
pkg_check_modules(BULLETPC REQUIRED IMPORTED_TARGET bullet)
hexplorer_add_library(bullet_sim bullet_world.cpp bullet_hardware.cpp bullet_simulation.cpp)
# Headers are included as "bullet/bullet_world.hpp".
target_include_directories(hexplorer_bullet_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hexplorer/sim>)
target_link_libraries(hexplorer_bullet_sim
  PUBLIC hexplorer::hexplorer hexplorer::sim hexplorer::plant hexplorer::control
  PRIVATE PkgConfig::BULLETPC fmt::fmt)
install(FILES bullet_world.hpp bullet_hardware.hpp bullet_simulation.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hexplorer/sim/bullet)

# hexplorerConfig.cmake includes this file when present: a static hexplorer_bullet_sim
# carries a $<LINK_ONLY:PkgConfig::BULLETPC> that consumers must be able to resolve (a
# shared one does not, so consumers of a shared build need no Bullet development files).
if(BUILD_SHARED_LIBS)
  file(WRITE ${PROJECT_BINARY_DIR}/hexplorerBulletDeps.cmake
"# hexplorer_bullet_sim is a shared library here: nothing to find.
")
else()
  file(WRITE ${PROJECT_BINARY_DIR}/hexplorerBulletDeps.cmake
"include(CMakeFindDependencyMacro)
find_dependency(PkgConfig)
if(NOT TARGET PkgConfig::BULLETPC)
  pkg_check_modules(BULLETPC REQUIRED IMPORTED_TARGET bullet)
endif()
")
endif()
install(FILES ${PROJECT_BINARY_DIR}/hexplorerBulletDeps.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexplorer)
