# hexplorer::plot — PNG figures: a small Cairo plotting helper (line plots, polygons, labels).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
hexplorer_add_part(plot SOURCES plot.cpp)
target_link_libraries(hexplorer_plot PRIVATE PkgConfig::CAIRO)
hexplorer_part_dependencies(plot PRIVATE "hexplorer_find_pkg(CAIRO cairo)")
