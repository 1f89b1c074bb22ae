# Installs a build tree into a temporary prefix, then configures, builds and runs one
# consumer per exported target (consumer/) against it with find_package(hexplorer).
#   cmake -DBUILD_DIR=… -DCONSUMER_SOURCE=… -DWORK_DIR=… -DGENERATOR=… -DCXX_COMPILER=…
#         -DCONSUME=hexplorer,kinematics,… -P install_and_consume.cmake
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
set(consume_arg "${CONSUME}")
string(REPLACE "," ";" CONSUME "${CONSUME}")
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

run_step(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
run_step(${CMAKE_COMMAND} -S "${CONSUMER_SOURCE}" -B "${WORK_DIR}/build" -G "${GENERATOR}"
         "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release
         "-DCONSUME=${consume_arg}")
run_step(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
# Each consumer runs from the install tree's copy of the model, not the source tree's, and
# writes its files (plot.png) into WORK_DIR.
foreach(part IN LISTS CONSUME)
  run_step("${WORK_DIR}/build/consume_${part}" "${prefix}/share/hexplorer/models/hexplorer.urdf" "${WORK_DIR}")
  string(STRIP "${last_output}" said)
  message(STATUS "${said}")
  if(NOT last_output MATCHES "^${part} ok")
    message(FATAL_ERROR "consume_${part} did not report '${part} ok'")
  endif()
endforeach()
