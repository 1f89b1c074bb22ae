# hexplorer::control — the non-real-time part of control: the feed-forward map file
# (include/hexplorer/io/feedforward_file.hpp).  The control laws themselves are header-only
# (include/hexplorer/control/).  yaml-cpp stays PRIVATE: the public header does not name it.
find_package(yaml-cpp REQUIRED)  # Debian 12: libyaml-cpp-dev 0.7, imported target yaml-cpp

hexplorer_add_library(control feedforward_file.cpp)
target_link_libraries(hexplorer_control PUBLIC hexplorer::hexplorer PRIVATE yaml-cpp)


# For a static hexplorer_control, consumers need yaml-cpp: hexplorerConfig.cmake may include
# this file (as it does hexplorerUrdfDeps.cmake) to find it.
file(WRITE ${PROJECT_BINARY_DIR}/hexplorerControlDeps.cmake
"include(CMakeFindDependencyMacro)
find_dependency(yaml-cpp)
")
install(FILES ${PROJECT_BINARY_DIR}/hexplorerControlDeps.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexplorer)
