# hexplorer-bench: speed targets as Google Benchmark programs (never as timed tests).
find_package(benchmark REQUIRED)
add_executable(hexplorer-bench bench_main.cpp bench_kinematics.cpp bench_fk_batch.cpp bench_gait.cpp bench_leg_node.cpp)
hexplorer_warnings(hexplorer-bench)
target_link_libraries(hexplorer-bench PRIVATE hexplorer::hexplorer hexplorer::gait hexplorer::description
                      benchmark::benchmark)
target_link_libraries(hexplorer-bench PRIVATE hexplorer::plant)  # bench_leg_node.cpp
target_sources(hexplorer-bench PRIVATE bench_sim_step.cpp bench_standing_start.cpp)
target_link_libraries(hexplorer-bench PRIVATE hexplorer::bullet)  # bench_sim_step.cpp
target_compile_definitions(hexplorer-bench PRIVATE
  HEXPLORER_MODEL="${PROJECT_SOURCE_DIR}/models/hexplorer.urdf")

# KDL's serial-chain FK as a reference point, when Debian's liborocos-kdl-dev is present.
find_package(orocos_kdl CONFIG QUIET)
if(orocos_kdl_FOUND)
  target_sources(hexplorer-bench PRIVATE bench_kdl.cpp)
  target_include_directories(hexplorer-bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(hexplorer-bench PRIVATE ${orocos_kdl_LIBRARIES})
  message(STATUS "hexplorer-bench: timing KDL ${orocos_kdl_VERSION} as a reference")
endif()
install(TARGETS hexplorer-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_sources(hexplorer-bench PRIVATE bench_can.cpp)  # BM_CanEncodeDecode (header-only codec)
# BM_RenderFrame / BM_EncodeFrame: the OSMesa renderer and the H.264 encoder of --video.
target_sources(hexplorer-bench PRIVATE bench_render.cpp)
target_link_libraries(hexplorer-bench PRIVATE hexplorer::render hexplorer::sim)
# BM_GeometryFit10k / BM_PwmMapFit: the calibration fits (calib/).
target_sources(hexplorer-bench PRIVATE bench_calib.cpp)
target_link_libraries(hexplorer-bench PRIVATE hexplorer::calib)
