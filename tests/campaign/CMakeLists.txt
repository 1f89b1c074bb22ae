# The campaign part: manifests, command lines and results (unit robustness), and the
# hexplorer-campaign app driving real and fake simulation processes (sim).
hexplorer_test(test_campaign_manifest SOURCES test_manifest.cpp LIBS hexplorer::campaign hexplorer::sim
               LABELS unit robustness)
hexplorer_test(test_campaign_slurm SOURCES test_slurm.cpp LIBS hexplorer::campaign LABELS unit)
if(TARGET hexplorer-campaign)
  find_package(nlohmann_json REQUIRED)
  hexplorer_test(test_campaign_app SOURCES test_campaign_app.cpp LIBS nlohmann_json::nlohmann_json LABELS sim)
  add_dependencies(test_campaign_app hexplorer-campaign hexplorer-sim)
  target_compile_definitions(test_campaign_app PRIVATE
    HEXPLORER_CAMPAIGN_APP="$<TARGET_FILE:hexplorer-campaign>" HEXPLORER_SIM_APP="$<TARGET_FILE:hexplorer-sim>")
endif()
