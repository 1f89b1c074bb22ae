# The minimal installation: configures SOURCE_DIR with every optional part, the tests, the
# benchmarks and the apps OFF, builds and installs it into a temporary prefix, checks that
# the installed package asks for no dependency beyond Eigen, urdfdom and tinyxml2, then
# builds and runs minimal/ against it (a leg node on the plant for one second).
#   cmake -DSOURCE_DIR=… -DWORK_DIR=… -DSHARED=ON|OFF [-DGENERATOR=Ninja] [-DCXX_COMPILER=…]
#         [-DLAUNCHER=ccache] -P minimal_install.cmake
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
if(NOT GENERATOR)
  set(GENERATOR Ninja)
endif()
set(compiler)
if(CXX_COMPILER)
  set(compiler "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
set(launcher)
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

set(off)
foreach(option IN ITEMS WITH_CAN WITH_PLOT WITH_SIM WITH_BULLET WITH_RENDER WITH_CALIB
                        BUILD_TESTS BUILD_BENCH BUILD_APPS)
  list(APPEND off -DHEXPLORER_${option}=OFF)
endforeach()
run_step(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/build" -G "${GENERATOR}" ${compiler} ${launcher}
         -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=${SHARED} ${off})
run_step(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run_step(${CMAKE_COMMAND} --install "${WORK_DIR}/build" --prefix "${prefix}")

# What the installed package will look for: the find_dependency (CMake packages) and
# hexplorer_find_pkg (pkg-config modules) lines of its parts.
file(GLOB deps_files "${prefix}/lib*/cmake/hexplorer/hexplorer-*-deps.cmake")
if(NOT deps_files)
  message(FATAL_ERROR "no hexplorer-*-deps.cmake installed under ${prefix}")
endif()
set(parts)
foreach(f IN LISTS deps_files)
  string(REGEX REPLACE ".*/hexplorer-(.*)-deps\\.cmake$" "\\1" part "${f}")
  list(APPEND parts ${part})
endforeach()
list(SORT parts)
if(NOT parts STREQUAL "cli;control;description;gait;hal;kinematics;plant")
  message(FATAL_ERROR "the minimal installation has the parts ${parts}")
endif()
set(wanted)
foreach(f IN LISTS deps_files)
  file(STRINGS "${f}" lines REGEX "(find_dependency|hexplorer_find_pkg)\\(")
  foreach(line IN LISTS lines)
    if(line MATCHES "find_dependency\\(([A-Za-z0-9_.-]+)")
      list(APPEND wanted ${CMAKE_MATCH_1})
    elseif(line MATCHES "hexplorer_find_pkg\\([A-Za-z0-9_]+ ([^)]*)\\)")
      list(APPEND wanted "pkg-config ${CMAKE_MATCH_1}")
    endif()
  endforeach()
endforeach()
list(REMOVE_DUPLICATES wanted)
list(SORT wanted)
message(STATUS "the installed package finds: ${wanted}")
foreach(name IN LISTS wanted)
  if(NOT name MATCHES "^(Eigen3|urdfdom|tinyxml2)$")
    message(FATAL_ERROR "the minimal installation depends on ${name}")
  endif()
endforeach()

run_step(${CMAKE_COMMAND} -S "${CMAKE_CURRENT_LIST_DIR}/minimal" -B "${WORK_DIR}/consumer" -G "${GENERATOR}"
         ${compiler} "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release)
run_step(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer")
run_step("${WORK_DIR}/consumer/leg_node_on_plant" "${prefix}/share/hexplorer/models/hexplorer.urdf")
message(STATUS "consumer said: ${last_output}")
if(NOT last_output MATCHES "^leg 1: 100 ticks in 1\\.00 s, mode homing")
  message(FATAL_ERROR "the leg node did not run 100 ticks homing")
endif()
