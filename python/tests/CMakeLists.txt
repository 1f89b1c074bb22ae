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
