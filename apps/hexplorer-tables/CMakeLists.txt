# hexplorer-tables: regenerates docs/results.md (thesis Tables 4.3–4.7 on our robot).
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
add_executable(hexplorer-tables main.cpp run_matrix.cpp claims.cpp markdown.cpp)
hexplorer_warnings(hexplorer-tables)
target_link_libraries(hexplorer-tables PRIVATE hexplorer::sim hexplorer::description hexplorer::gait hexplorer::cli
                      CLI11::CLI11 fmt::fmt)
target_compile_definitions(hexplorer-tables PRIVATE
  HEXPLORER_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/hexplorer.urdf")
install(TARGETS hexplorer-tables RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
