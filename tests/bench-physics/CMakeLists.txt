# Benchmarks (owner: physics; label bench, release preset): x86-64 instructions per full
# per-pair update (rattle_report_update: speeds, drag, Eq. 8, impact class and v_d, RMS, index,
# dB), with the double reference (rattle_ref_report_update) measured in the same run.
if(NOT RATTLE_BENCH OR NOT TARGET rattle_ref)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/tests/bench/RattleBench.cmake)
# RattleBench.cmake sets the runner in the scope of its first includer only (include_guard):
# name it here too until the harness caches it.
if(NOT RATTLE_BENCH_RUNNER)
  set(RATTLE_BENCH_RUNNER ${PROJECT_SOURCE_DIR}/tests/bench/callgrind_bench.sh)
endif()
add_executable(bench_physics bench_physics.c)
target_link_libraries(bench_physics PRIVATE rattle rattle_ref rattle_bench_support)
rattle_warnings(bench_physics)
set(n 1000)
rattle_add_callgrind_bench(pair_update_kinematic bench_physics rattle_report_update ${n}
                           BASELINE rattle_ref_report_update ${n} ARGS kinematic ${n})
rattle_add_callgrind_bench(pair_update_paper bench_physics rattle_report_update ${n}
                           BASELINE rattle_ref_report_update ${n} ARGS paper ${n})
rattle_add_callgrind_bench(pair_update_drag_model bench_physics rattle_report_update ${n}
                           BASELINE rattle_ref_report_update ${n} ARGS model ${n})
rattle_add_callgrind_bench(gear_coef_init bench_physics rattle_gear_coef_init 100
                           BASELINE rattle_ref_gear_from_params 100 ARGS init 100)
