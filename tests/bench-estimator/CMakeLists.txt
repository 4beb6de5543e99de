# Estimator benchmark (label bench): x86-64 instructions per pinion speed sample in
# rattle_est_push(), counted by callgrind, with the double twin rattle_ref_est_push() measured in
# the same run as the baseline. Run: cmake --preset release && cmake --build --preset release
# --target bench   (or ctest --preset release -R bench.est_).
if(NOT RATTLE_BENCH OR NOT TARGET rattle_ref)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/tests/bench/RattleBench.cmake)
# RattleBench.cmake is include_guard(GLOBAL) but sets RATTLE_BENCH_RUNNER in the including
# directory's scope only; when tests/bench included it first, the variable is not visible here.
if(NOT RATTLE_BENCH_RUNNER)
  set(RATTLE_BENCH_RUNNER ${PROJECT_SOURCE_DIR}/tests/bench/callgrind_bench.sh)
endif()
add_executable(bench_est bench_est.c)
target_link_libraries(bench_est PRIVATE rattle rattle_ref rattle_bench_support m)
rattle_warnings(bench_est)
set(n 30000) # samples per run (BENCH_SAMPLES): the figures are per sample
rattle_add_callgrind_bench(est_push_1k_frame bench_est rattle_est_push ${n}
                           BASELINE rattle_ref_est_push ${n} ARGS 1000 3)
rattle_add_callgrind_bench(est_push_1k_batch bench_est rattle_est_push ${n}
                           BASELINE rattle_ref_est_push ${n} ARGS 1000 1000)
rattle_add_callgrind_bench(est_push_5k_batch bench_est rattle_est_push ${n}
                           BASELINE rattle_ref_est_push ${n} ARGS 5000 1000)
rattle_add_callgrind_bench(est_period_end bench_est rattle_est_period_end 1000 ARGS 1000 period)
