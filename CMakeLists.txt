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

option(HEXPLORER_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HEXPLORER_BUILD_BENCH "Build hexplorer-bench (Google Benchmark)" ON)
option(HEXPLORER_BUILD_APPS "Build the apps" ON)
option(BUILD_SHARED_LIBS "Build the compiled parts as shared libraries" ON)
option(HEXPLORER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEXPLORER_FUZZ "Build the libFuzzer targets (tests/fuzz/, needs clang)" OFF)

include(GNUInstallDirs)
# Installed binaries find the installed shared libraries.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HexplorerWarnings)
include(HexplorerLibrary)

if(HEXPLORER_SANITIZE)
  # -O1 keeps a Debug build with sanitizers fast enough for CI (the brute-force tests)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)

# ---------------------------------------------------------------- header-only core
add_library(hexplorer INTERFACE)
add_library(hexplorer::hexplorer ALIAS hexplorer)
target_include_directories(hexplorer INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(hexplorer INTERFACE cxx_std_20)
target_link_libraries(hexplorer INTERFACE Eigen3::Eigen)
install(TARGETS hexplorer EXPORT hexplorerTargets)
install(DIRECTORY include/hexplorer DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Compiled parts; each adds one exported target hexplorer::<name>.
add_subdirectory(src)
add_subdirectory(sim)
add_subdirectory(calib)

install(FILES models/hexplorer.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/hexplorer/models)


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
