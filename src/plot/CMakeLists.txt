# hexplorer::plot — small Cairo plotting helper (PNG figures for apps and docs).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(hexplorer_plot plot.cpp)
add_library(hexplorer::plot ALIAS hexplorer_plot)
set_target_properties(hexplorer_plot PROPERTIES EXPORT_NAME plot POSITION_INDEPENDENT_CODE ON)
target_include_directories(hexplorer_plot PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(hexplorer_plot PUBLIC cxx_std_20)
# Cairo is an implementation detail: plot.hpp does not include it.
target_link_libraries(hexplorer_plot PRIVATE PkgConfig::CAIRO)
hexplorer_warnings(hexplorer_plot)
install(TARGETS hexplorer_plot EXPORT hexplorerTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
