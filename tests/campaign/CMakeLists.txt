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
# The robust-walking campaigns on Bullet's defaults from a standing start (label slow, not
# run by CI: 20–500 runs each, docs/campaigns.md "The campaigns as tests"): every grid run
# clean, at least 99 % of the random runs.  HEXPLORER_JOBS runs at a time (default 2),
# HEXPLORER_CAMPAIGN_RUNS=N only the first N of each manifest.
if(TARGET hexplorer-campaign)
  set(_walk --backend bullet --start standing)
  # name | share of clean runs asked | wall-clock limit [s] | hexplorer-campaign generate options
  set(_campaigns
    "SlowCampaign.CrabEvery15DegreesAtSixSpeedsIsClean|1|14400|--kind grid --duration 60 --heading-step 15 --speeds 0.002,0.005,0.01,0.02,0.035,0.05 --id-prefix h15-"
    "SlowCampaign.CrabEvery5DegreesIsClean|1|7200|--kind grid --duration 60 --heading-step 5 --speeds 0.01 --id-prefix h5-"
    "SlowCampaign.TurnsAloneAndWhileCrabbingOnFourHeadingsAreClean|1|3600|--kind grid --duration 60 --heading-step 90 --speeds 0,0.01 --yaw-rates -0.15,-0.05,0.05,0.15 --id-prefix turn-"
    "SlowCampaign.AbruptHeadingChangesAndStopsAreClean|1|10800|--kind schedule --duration 60 --heading-step 45 --speeds 0.01,0.05 --id-prefix sched-"
    "SlowCampaign.RandomCommandsAndWorldsAreClean99Percent|0.99|14400|--kind random --duration 30 --runs 500 --seed 2026 --speed-max 0.05 --id-prefix rnd-")
  foreach(_c IN LISTS _campaigns)
    string(REPLACE "|" ";" _f "${_c}")
    list(GET _f 0 _name)
    list(GET _f 1 _share)
    list(GET _f 2 _limit)
    list(GET _f 3 _options)
    separate_arguments(_options UNIX_COMMAND "${_options}")
    string(REPLACE "." "-" _dir "${_name}")
    add_test(NAME ${_name}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slow_campaign.sh $<TARGET_FILE:hexplorer-campaign>
        ${CMAKE_BINARY_DIR}/slow-campaigns/${_dir} ${_share} ${_walk} ${_options})
    set_tests_properties(${_name} PROPERTIES LABELS slow TIMEOUT ${_limit} PROCESSORS 2)
  endforeach()
endif()
