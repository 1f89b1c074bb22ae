# hexplorer::bullet — the Bullet physics backend of the simulation: a btMultiBody of body +
# six legs driven through the plant's drive models, its HAL backend and the BulletSimulation
# runner.  Bullet 3.24 comes in through pkg-config (Debian's BulletConfig.cmake has relative
# paths and no targets); the imported target makes its headers SYSTEM.  Bullet stays
# PRIVATE: no public header includes it.
pkg_check_modules(BULLETPC REQUIRED IMPORTED_TARGET bullet)
find_package(fmt REQUIRED)
hexplorer_add_part(bullet SOURCES bullet_world.cpp bullet_world_step.cpp bullet_hardware.cpp bullet_simulation.cpp)
target_link_libraries(hexplorer_bullet
  PUBLIC hexplorer::hexplorer hexplorer::sim hexplorer::plant hexplorer::control
  PRIVATE PkgConfig::BULLETPC fmt::fmt)
hexplorer_part_dependencies(bullet PRIVATE "find_dependency(fmt)" "hexplorer_find_pkg(BULLETPC bullet)")
