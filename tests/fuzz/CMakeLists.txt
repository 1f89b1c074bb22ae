# libFuzzer targets (label `fuzz`): the CAN frame decoder, the candump log reader and the
# calibration log readers.
# Built only with -DHEXPLORER_FUZZ=ON and clang (Debian's clang-14 with libclang-rt-14-dev;
# scripts/test.sh configures build-fuzz/ so).  Each ctest is a bounded smoke run
# (HEXPLORER_FUZZ_RUNS executions); for a long local run:
#   build-fuzz/tests/fuzz/fuzz_can_frame -runs=1000000 <dir> tests/fuzz/corpus/frame
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HEXPLORER_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14, got ${CMAKE_CXX_COMPILER_ID}")
endif()
set(HEXPLORER_FUZZ_RUNS 200000 CACHE STRING "executions per fuzz target in the ctest smoke run")

function(hexplorer_fuzzer name corpus)
  add_executable(${name} ${ARGN})
  hexplorer_warnings(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(${name} PRIVATE Eigen3::Eigen)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  # libFuzzer adds what it finds to its first corpus directory: a scratch copy in the
  # build tree, the checked-in seeds second (read only).
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
  file(MAKE_DIRECTORY ${scratch})
  add_test(NAME ${name}
           COMMAND ${name} -runs=${HEXPLORER_FUZZ_RUNS} -max_total_time=300 -artifact_prefix=${scratch}/ ${scratch}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 400)
endfunction()

hexplorer_fuzzer(fuzz_can_frame frame fuzz_can_frame.cpp)
# The reader's own source, compiled into the target so it is instrumented.
hexplorer_fuzzer(fuzz_candump candump fuzz_candump.cpp ${PROJECT_SOURCE_DIR}/src/can/candump_log.cpp)
# The calibration log readers (CSV and candump forms), with the sources they call.
hexplorer_fuzzer(fuzz_calib_logs calib fuzz_calib_logs.cpp ${PROJECT_SOURCE_DIR}/calib/logs.cpp
                 ${PROJECT_SOURCE_DIR}/src/can/candump_log.cpp)
