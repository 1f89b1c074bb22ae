# hexplorer::campaign — many simulation runs: manifests (parse, check, generate), the
# hexplorer-sim command line a run determines, the local runner (POSIX processes), results
# and their summary and plots.  sim is PUBLIC: a manifest's world is hexplorer-sim's
# (hexplorer/sim/world.hpp).  nlohmann-json stays PRIVATE: no public header includes it; so
# does plot (the figures).
find_package(nlohmann_json REQUIRED)
hexplorer_add_part(campaign SOURCES manifest.cpp generate.cpp command_line.cpp results.cpp runner.cpp slurm.cpp compare.cpp
                   summary.cpp summary_plots.cpp)
target_link_libraries(hexplorer_campaign PUBLIC hexplorer::sim PRIVATE hexplorer::plot nlohmann_json::nlohmann_json)
hexplorer_part_dependencies(campaign PRIVATE "find_dependency(nlohmann_json)")
