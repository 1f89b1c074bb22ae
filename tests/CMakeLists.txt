find_package(GTest REQUIRED)
include(GoogleTest)

# The unit tests' executables alone: the sanitizer build makes and runs only these
# (scripts/build.sh asan), not the simulations it would not run.
add_custom_target(hexplorer_unit_tests)

# hexplorer_test(<name> SOURCES <files…> [LIBS <targets…>] LABELS <labels…>)
# One executable per test file; ctest sees each TEST() through gtest_discover_tests.
function(hexplorer_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  if("unit" IN_LIST T_LABELS)
    add_dependencies(hexplorer_unit_tests ${name})
  endif()
  hexplorer_warnings(${name})
  # Tests that count allocations replace the global operator new/delete with malloc/free;
  # GCC 12 at -O1+ then flags gtest's own new/delete pairs as mismatched (a false positive).
  target_compile_options(${name} PRIVATE -Wno-mismatched-new-delete)
  target_link_libraries(${name} PRIVATE hexplorer::hexplorer GTest::gtest_main GTest::gmock ${T_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    HEXPLORER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HEXPLORER_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  # The labels are set once ctest knows the tests (the list gtest_discover_tests leaves in
  # <name>_TESTS): passed through its PROPERTIES, a second label became a property name.
  set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${labels_file}"
       "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
endfunction()

add_subdirectory(architecture)
add_subdirectory(cli)
add_subdirectory(kinematics)
add_subdirectory(model)
add_subdirectory(gait)
add_subdirectory(install)
add_subdirectory(sim)
add_subdirectory(campaign)
add_subdirectory(control)
add_subdirectory(hal)
add_subdirectory(calib)
add_subdirectory(can)
add_subdirectory(cluster)
add_subdirectory(render)
add_subdirectory(apps)
