# rattle_add_callgrind_bench(): deterministic instruction-count benchmarks with callgrind.
#
#   (tests/bench/CMakeLists.txt includes this file; every benchmark is declared there)
#   rattle_add_callgrind_bench(<name> <driver_target> <function_pattern> <calls_per_run>
#                              [BASELINE <ref_function_pattern> <ref_calls_per_run>]
#                              [ARGS <driver args>...])
#
# Adds the CTest `bench.<name>` (label `bench`) and hooks it into the custom target `bench`
# (`cmake --build --preset release --target bench`, or `ctest --preset release`).
# The test runs the driver once under `valgrind --tool=callgrind --toggle-collect=<pattern>`, so
# only instructions executed inside the measured function (and its callees) are counted: nothing
# is subtracted by hand. It prints instructions per call = collected Ir / calls_per_run.
# With BASELINE, the same run also toggles <ref_function_pattern>; the driver must call
# rattle_bench_phase_end() (bench_support.h, link target rattle_bench_support) after the
# fixed-point calls and before the reference calls: callgrind dumps at that point, so the two
# phases are counted separately, and the ratio fixed/reference is printed.
# Rules for drivers: each pattern must match one function that does not call another matching
# function (a nested match toggles collection off); link nothing dynamically that the measured
# function calls lazily (drivers get -Wl,-z,now so PLT resolution happens before collection).
# Benchmarks print figures only; they fail only when valgrind or the driver fails.
find_program(RATTLE_VALGRIND valgrind REQUIRED)

add_library(rattle_bench_support STATIC ${CMAKE_CURRENT_LIST_DIR}/bench_support.c)
target_include_directories(rattle_bench_support PUBLIC ${CMAKE_CURRENT_LIST_DIR})
rattle_warnings(rattle_bench_support)

add_custom_target(bench
  COMMAND ${CMAKE_CTEST_COMMAND} -L bench -V
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  COMMENT "callgrind instruction counts (label bench)"
  USES_TERMINAL)

function(rattle_add_callgrind_bench name driver pattern calls)
  cmake_parse_arguments(PARSE_ARGV 4 RB "" "" "BASELINE;ARGS")
  target_link_options(${driver} PRIVATE -Wl,-z,now)
  set(base_args)
  if(RB_BASELINE)
    list(GET RB_BASELINE 0 bpat)
    list(GET RB_BASELINE 1 bcalls)
    set(base_args --base ${bpat} --base-calls ${bcalls})
  endif()
  set(runner ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/callgrind_bench.sh)
  add_test(NAME bench.${name}
    COMMAND ${runner} --valgrind ${RATTLE_VALGRIND} --name ${name}
            --fn ${pattern} --calls ${calls} ${base_args}
            --build-type "${CMAKE_BUILD_TYPE}" -- $<TARGET_FILE:${driver}> ${RB_ARGS})
  set_tests_properties(bench.${name} PROPERTIES LABELS bench)
  add_dependencies(bench ${driver})
endfunction()
