# Benchmarks (label `bench`; never pass/fail on figures). Instruction counts per call, counted
# by callgrind (deterministic), for the release preset:
#     cmake --preset release && cmake --build --preset release --target bench
#     (or: ctest --preset release)
#
# Reusable: rattle_add_callgrind_bench(<name> <driver_target> <function_pattern> <calls_per_run>
#                                      [BASELINE <ref_function_pattern> <ref_calls_per_run>]
#                                      [ARGS <driver args>...])
#   - include(${PROJECT_SOURCE_DIR}/tests/bench/RattleBench.cmake) first (include-guarded), so
#     it works from any tests/<area>/CMakeLists.txt whatever the directory order.
#   - <function_pattern> is callgrind's --toggle-collect pattern: only instructions inside that
#     function and its callees are counted (no hand subtraction). It must match one function
#     that does not call another matching one.
#   - BASELINE: the same valgrind run also collects <ref_function_pattern>; the driver calls
#     rattle_bench_phase_end() (bench_support.h; link rattle_bench_support) between the
#     fixed-point calls and the reference calls. The ratio fixed/double is printed.
#   - Output line: "bench <name> [<build type>]: <fn> = X instructions/call (...); baseline
#     <ref> = Y instructions/call; ratio fixed/double = Z".
# Example (estimator owner):
#   include(${PROJECT_SOURCE_DIR}/tests/bench/RattleBench.cmake)
#   add_executable(bench_est bench_est.c)
#   target_link_libraries(bench_est PRIVATE rattle rattle_ref rattle_bench_support)
#   rattle_add_callgrind_bench(est_push bench_est rattle_est_push 10000
#                              BASELINE rattle_ref_est_push 10000)
if(NOT RATTLE_BENCH)
  return()
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/RattleBench.cmake)

if(TARGET rattle_ref)
  add_executable(bench_fix bench_fix.c)
  target_link_libraries(bench_fix PRIVATE rattle rattle_ref rattle_bench_support)
  rattle_warnings(bench_fix)
  set(n 4096)
  rattle_add_callgrind_bench(fix_q16_mul bench_fix rattle_q16_mul ${n}
                             BASELINE rattle_ref_mul ${n} ARGS mul)
  rattle_add_callgrind_bench(fix_div_q bench_fix rattle_div_q ${n}
                             BASELINE rattle_ref_div ${n} ARGS div)
  rattle_add_callgrind_bench(fix_udiv_q64 bench_fix rattle_udiv_q64 ${n}
                             BASELINE rattle_ref_div ${n} ARGS udiv)
  rattle_add_callgrind_bench(fix_sqrt_uq bench_fix rattle_sqrt_uq ${n}
                             BASELINE rattle_ref_sqrt ${n} ARGS sqrt)
  rattle_add_callgrind_bench(fix_isqrt64 bench_fix rattle_isqrt64 ${n}
                             BASELINE rattle_ref_sqrt ${n} ARGS isqrt)
  rattle_add_callgrind_bench(fix_log2_uq bench_fix rattle_log2_uq ${n}
                             BASELINE rattle_ref_log2 ${n} ARGS log2)
  rattle_add_callgrind_bench(fix_exp2_uq bench_fix rattle_exp2_uq ${n}
                             BASELINE rattle_ref_exp2 ${n} ARGS exp2)
  rattle_add_callgrind_bench(fix_exp_neg_q16 bench_fix rattle_exp_neg_q16 ${n}
                             BASELINE rattle_ref_exp ${n} ARGS expneg)
  rattle_add_callgrind_bench(fix_sincos_q31 bench_fix rattle_sincos_q31 ${n}
                             BASELINE rattle_ref_sincos_turns ${n} ARGS sincos)
  rattle_add_callgrind_bench(fix_sincos_fast_q31 bench_fix rattle_sincos_fast_q31 ${n}
                             BASELINE rattle_ref_sincos_turns ${n} ARGS sincos_fast)
  rattle_add_callgrind_bench(fix_asin_q30 bench_fix rattle_asin_q30 ${n}
                             BASELINE rattle_ref_asin_turns ${n} ARGS asin)
endif()
