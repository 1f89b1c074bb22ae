# The installed package, as users link it (find_package(hexplorer) from a temporary prefix).
#
# InstallAndConsume: installs this build and builds and runs one consumer per exported
# target (consumer/), each linking only its target.
get_property(parts GLOBAL PROPERTY HEXPLORER_PARTS)
string(REPLACE ";" "," consume "hexplorer;${parts}")
add_test(NAME InstallAndConsume
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCONSUME=${consume}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(InstallAndConsume PROPERTIES LABELS "unit" TIMEOUT 600)

# InstallAndConsumeMinimal{Shared,Static}: this source tree configured with every optional
# part OFF, built, installed and consumed by a leg node on the plant (minimal/), as shared
# and as static libraries.
foreach(kind IN ITEMS Shared Static)
  set(shared OFF)
  if(kind STREQUAL Shared)
    set(shared ON)
  endif()
  add_test(NAME InstallAndConsumeMinimal${kind}
    COMMAND ${CMAKE_COMMAND}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/minimal-${kind}
      -DSHARED=${shared}
      -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/minimal_install.cmake)
  set_tests_properties(InstallAndConsumeMinimal${kind} PROPERTIES LABELS "unit" TIMEOUT 600)
endforeach()
