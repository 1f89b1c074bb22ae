cmake_minimum_required(VERSION 3.25)
project(hexplorer VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Real-time controller library for the Hexplorer hexapod")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
# Built by scikit-build-core (pip): the Python package's defaults, before the options below.
if(DEFINED SKBUILD)
  include(HexplorerPythonDefaults)
endif()

option(HEXPLORER_BUILD_TESTS "Build the GoogleTest suites (needs every HEXPLORER_WITH_* part)" ON)
option(HEXPLORER_BUILD_BENCH "Build hexplorer-bench (Google Benchmark; needs every part)" ON)
option(HEXPLORER_BUILD_APPS "Build the apps (need every part)" ON)
# Optional parts, by the dependencies they bring.  With all of them OFF (and tests, bench
# and apps OFF) the library needs a compiler, CMake, Eigen, urdfdom and tinyxml2 only:
# the core (kinematics, gait, control, hal), the robot description and the plant backend.
option(HEXPLORER_WITH_CAN "The CAN part: candump logs, SocketCAN bus and transport, remote leg I/O (Linux headers)" ON)
option(HEXPLORER_WITH_PLOT "The plot part: PNG figures (Cairo)" ON)
option(HEXPLORER_WITH_SIM "The sim part: kinematic and plant simulations, telemetry, reports, plots (fmt, nlohmann-json; needs HEXPLORER_WITH_PLOT)" ON)
option(HEXPLORER_WITH_BULLET "The bullet part: the physics backend (Bullet; needs HEXPLORER_WITH_SIM)" ON)
option(HEXPLORER_WITH_RENDER "The render part: off-screen renderer, PNG and MP4 (OSMesa, FFmpeg, Cairo; needs HEXPLORER_WITH_SIM)" ON)
option(HEXPLORER_WITH_CALIB "The calib part: Ceres fits, feed-forward map files (Ceres, yaml-cpp; needs HEXPLORER_WITH_PLOT and _CAN)" ON)
# The campaign part follows the sim part unless set: a build without the simulation has
# nothing for a campaign to run.
option(HEXPLORER_WITH_CAMPAIGN "The campaign part: manifests, the local runner, results and their summary (nlohmann-json; needs HEXPLORER_WITH_SIM)" ${HEXPLORER_WITH_SIM})
option(HEXPLORER_WITH_PYTHON "The Python package hexplorer (python/: nanobind; ON when built by pip through scikit-build-core)" OFF)
option(BUILD_SHARED_LIBS "Build the compiled parts as shared libraries" ON)
option(HEXPLORER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEXPLORER_FUZZ "Build the libFuzzer targets (tests/fuzz/, needs clang)" OFF)

foreach(pair IN ITEMS SIM:PLOT BULLET:SIM RENDER:SIM CALIB:PLOT CALIB:CAN CAMPAIGN:SIM)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 part)
  list(GET pair 1 needs)
  if(HEXPLORER_WITH_${part} AND NOT HEXPLORER_WITH_${needs})
    message(FATAL_ERROR "HEXPLORER_WITH_${part}=ON needs HEXPLORER_WITH_${needs}=ON")
  endif()
endforeach()
foreach(what IN ITEMS TESTS BENCH APPS)
  if(HEXPLORER_BUILD_${what})
    foreach(part IN ITEMS CAN PLOT SIM BULLET RENDER CALIB CAMPAIGN)
      if(NOT HEXPLORER_WITH_${part})
        message(FATAL_ERROR "HEXPLORER_BUILD_${what}=ON needs every part; HEXPLORER_WITH_${part} is OFF "
                            "(set HEXPLORER_BUILD_${what}=OFF for a reduced build)")
      endif()
    endforeach()
  endif()
endforeach()

include(GNUInstallDirs)
# Installed binaries find the installed shared libraries.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
include(CMakePackageConfigHelpers)
include(HexplorerWarnings)
include(HexplorerLibrary)

if(HEXPLORER_SANITIZE)
  # -O1 keeps a Debug build with sanitizers fast enough for CI (the brute-force tests)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1)
  # Line tables only (after the Debug build's -g, so they win): the sanitizers' reports keep
  # their file:line frames without the compile time of full debug info (CI's budget).
  add_compile_options(-g1)
  # GCC 12 with the sanitizers' instrumentation at -O1 reports std::regex's own std::function
  # members as maybe-uninitialized (a false positive inside libstdc++); the Release build
  # keeps the warning.
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)

# ---------------------------------------------------------------- parts
# The real-time core (header-only kinematics, gait, control, hal; kinematics and gait have
# small compiled set-up parts), the robot description, the plant backend; then the optional
# parts.  Dependencies run one way (docs/architecture.md).
add_subdirectory(src)
if(HEXPLORER_WITH_SIM)
  add_subdirectory(sim)
endif()
if(HEXPLORER_WITH_CAMPAIGN)
  add_subdirectory(src/campaign)
endif()
if(HEXPLORER_WITH_CALIB)
  add_subdirectory(calib)
endif()

# hexplorer::hexplorer — the real-time core in one name: what a robot binary links.
add_library(hexplorer INTERFACE)
add_library(hexplorer::hexplorer ALIAS hexplorer)
target_link_libraries(hexplorer INTERFACE hexplorer::kinematics hexplorer::gait hexplorer::hal hexplorer::control)
install(TARGETS hexplorer EXPORT hexplorerTargets)
install(FILES include/hexplorer/hexplorer.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hexplorer)
install(FILES models/hexplorer.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/hexplorer/models)
get_property(HEXPLORER_PARTS GLOBAL PROPERTY HEXPLORER_PARTS)
string(REPLACE ";" " " HEXPLORER_INSTALLED_PARTS "${HEXPLORER_PARTS}")
message(STATUS "hexplorer parts: ${HEXPLORER_INSTALLED_PARTS}")

if(HEXPLORER_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(HEXPLORER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HEXPLORER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# After the tests: the Python suite registers with ctest (python/tests/).
if(HEXPLORER_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(HEXPLORER_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# ---------------------------------------------------------------- package export
install(EXPORT hexplorerTargets NAMESPACE hexplorer:: FILE hexplorerTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexplorer)
configure_package_config_file(cmake/hexplorerConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hexplorerConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexplorer)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hexplorerConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hexplorerConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hexplorerConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexplorer)
