# The Python package's pytest suite (label python): one ctest test per file, against the
# package assembled in the build tree (PYTHONPATH), with the C++ programs whose output the
# tests compare against (kinematics_dump; hexplorer-sim).
add_executable(kinematics_dump kinematics_dump.cpp)
hexplorer_warnings(kinematics_dump)
target_link_libraries(kinematics_dump PRIVATE hexplorer::hexplorer hexplorer::description)

file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file IN LISTS py_tests)
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HEXPLORER_SOURCE_DIR=${PROJECT_SOURCE_DIR};HEXPLORER_KINEMATICS_DUMP=$<TARGET_FILE:kinematics_dump>;HEXPLORER_SIM_APP=$<TARGET_FILE:hexplorer-sim>;HEXPLORER_CALIBRATE_APP=$<TARGET_FILE:hexplorer-calibrate>;HEXPLORER_CAMPAIGN_APP=$<TARGET_FILE:hexplorer-campaign>")
endforeach()

# The examples (examples/python/) run as tests: each exits non-zero when its result is wrong
# (the walk does not walk; Table 4.3's row differs from docs/results.md).
set(examples ${PROJECT_SOURCE_DIR}/examples/python)
add_test(NAME python.example_walk_and_plot
         COMMAND ${Python_EXECUTABLE} ${examples}/walk_and_plot.py --out ${CMAKE_CURRENT_BINARY_DIR}/examples --snapshot)
add_test(NAME python.example_duty_factor_sweep
         COMMAND ${Python_EXECUTABLE} ${examples}/duty_factor_sweep.py --out ${CMAKE_CURRENT_BINARY_DIR}/examples
                 --check ${PROJECT_SOURCE_DIR}/docs/results.md)
set_tests_properties(python.example_walk_and_plot python.example_duty_factor_sweep PROPERTIES
  LABELS python TIMEOUT 600 ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg")
