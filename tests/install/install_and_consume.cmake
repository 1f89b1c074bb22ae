# cmake -DBUILD_DIR=… -DCONSUMER_SOURCE=… -DWORK_DIR=… -DGENERATOR=… -P install_and_consume.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
run(${CMAKE_COMMAND} -S "${CONSUMER_SOURCE}" -B "${WORK_DIR}/build" -G "${GENERATOR}"
    "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
# Run it from the install tree's copy of the model, not the source tree's.
run("${WORK_DIR}/build/consumer" "${prefix}/share/hexplorer/models/hexplorer.urdf")
message(STATUS "consumer said:\n${last_output}")
if(NOT last_output MATCHES "home foot")
  message(FATAL_ERROR "consumer output lacks the home foot line")
endif()
