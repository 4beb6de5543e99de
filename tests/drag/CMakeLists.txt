# Drag (lib/src/drag_*.c, lib/src/oil_viscosity.c): unit tests (every field's check, input
# envelope, limits, constant mode, cache) and accuracy against lib/ref/ref_drag.c.
if(TARGET cmocka::cmocka)
  set(RATTLE_CMOCKA cmocka::cmocka)
else()
  set(RATTLE_CMOCKA cmocka)
endif()

add_executable(test_drag_unit test_drag_unit.c)
target_link_libraries(test_drag_unit PRIVATE rattle rattle_ref ${RATTLE_CMOCKA} m)
rattle_warnings(test_drag_unit)
add_test(NAME drag_unit COMMAND test_drag_unit)
set_tests_properties(drag_unit PROPERTIES LABELS unit)

add_executable(test_drag_accuracy test_drag_accuracy.c)
target_link_libraries(test_drag_accuracy PRIVATE rattle rattle_ref m)
rattle_warnings(test_drag_accuracy)
add_test(NAME drag_accuracy COMMAND test_drag_accuracy)
set_tests_properties(drag_accuracy PROPERTIES LABELS accuracy)

# Benchmarks (label bench): instructions per drag evaluation (callgrind), reference as baseline.
if(RATTLE_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/tests/bench/RattleBench.cmake)
  include(${PROJECT_SOURCE_DIR}/tests/bench/RattleBench.cmake)
  if(NOT RATTLE_BENCH_RUNNER)
    set(RATTLE_BENCH_RUNNER ${PROJECT_SOURCE_DIR}/tests/bench/callgrind_bench.sh)
  endif()
  add_executable(bench_drag bench_drag.c)
  target_link_libraries(bench_drag PRIVATE rattle rattle_ref rattle_bench_support)
  rattle_warnings(bench_drag)
  rattle_add_callgrind_bench(drag_torque bench_drag rattle_drag_torque 1000
                             BASELINE rattle_ref_drag_torque 1000 ARGS torque 1000)
  rattle_add_callgrind_bench(drag_torque_prep bench_drag rattle_drag_torque_prep 1000
                             BASELINE rattle_ref_drag_torque 1000 ARGS prep 1000)
  rattle_add_callgrind_bench(drag_cache_hit bench_drag rattle_drag_torque_cached 1000
                             BASELINE rattle_ref_drag_torque 1000 ARGS hit 1000)
endif()
