# hexplorer::plot — small Cairo plotting helper (PNG figures for apps and docs).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
hexplorer_add_library(plot plot.cpp)
target_include_directories(hexplorer_plot PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(hexplorer_plot PUBLIC cxx_std_20)
# Cairo is an implementation detail: plot.hpp does not include it.
target_link_libraries(hexplorer_plot PRIVATE PkgConfig::CAIRO)
