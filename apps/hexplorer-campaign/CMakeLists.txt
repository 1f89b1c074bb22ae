# hexplorer-campaign: many hexplorer-sim runs from a manifest, and their summary (docs/campaigns.md).
find_package(CLI11 CONFIG REQUIRED)
add_executable(hexplorer-campaign main.cpp slurm_command.cpp)
hexplorer_warnings(hexplorer-campaign)
target_link_libraries(hexplorer-campaign PRIVATE hexplorer::campaign hexplorer::cli CLI11::CLI11)
# It runs the hexplorer-sim beside it: build that too.
add_dependencies(hexplorer-campaign hexplorer-sim)
install(TARGETS hexplorer-campaign RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
