# hexplorer::control — the non-real-time part of control: the feed-forward map file
# (include/hexplorer/io/feedforward_file.hpp).  The control laws themselves are header-only
# (include/hexplorer/control/).  yaml-cpp stays PRIVATE: the public header does not name it.
find_package(yaml-cpp REQUIRED)  # Debian 12: libyaml-cpp-dev 0.7, imported target yaml-cpp

add_library(hexplorer_control feedforward_file.cpp)  # SHARED or STATIC per BUILD_SHARED_LIBS
add_library(hexplorer::control ALIAS hexplorer_control)
set_target_properties(hexplorer_control PROPERTIES
  EXPORT_NAME control
  OUTPUT_NAME hexplorer_control
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
hexplorer_warnings(hexplorer_control)
target_link_libraries(hexplorer_control PUBLIC hexplorer::hexplorer PRIVATE yaml-cpp)

install(TARGETS hexplorer_control EXPORT hexplorerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# For a static hexplorer_control, consumers need yaml-cpp: hexplorerConfig.cmake may include
# this file (as it does hexplorerUrdfDeps.cmake) to find it.
file(WRITE ${PROJECT_BINARY_DIR}/hexplorerControlDeps.cmake
"include(CMakeFindDependencyMacro)
find_dependency(yaml-cpp)
")
install(FILES ${PROJECT_BINARY_DIR}/hexplorerControlDeps.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexplorer)
