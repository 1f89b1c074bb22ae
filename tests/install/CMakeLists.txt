# Installs the project into a temporary prefix and builds a consumer project against it
# with find_package(hexplorer): the way a robot binary links the library.
add_test(NAME InstallAndConsume
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
    -DGENERATOR=${CMAKE_GENERATOR}
    -DMODEL=${PROJECT_SOURCE_DIR}/models/hexplorer.urdf
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(InstallAndConsume PROPERTIES LABELS "unit" TIMEOUT 600)
