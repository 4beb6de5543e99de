# Benchmarks (label `bench`; never pass/fail on figures). Instruction counts per call, counted
# by callgrind (deterministic), for the release preset:
#     cmake --preset release && cmake --build --preset release --target bench
#     (or: ctest --preset release)
#
# Reusable: rattle_add_callgrind_bench(<name> <driver_target> <function_pattern> <calls_per_run>
#                                      [BASELINE <ref_function_pattern> <ref_calls_per_run>]
#                                      [ARGS <driver args>...])
#   - <function_pattern> is callgrind's --toggle-collect pattern: only instructions inside that
#     function and its callees are counted (no hand subtraction). It must match one function
#     that does not call another matching one.
#   - BASELINE: the same valgrind run also collects <ref_function_pattern>; the driver calls
#     rattle_bench_phase_end() (bench_support.h; link rattle_bench_support) between the
#     fixed-point calls and the reference calls. The ratio fixed/double is printed.
#   - Output line: "bench <name> [<build type>]: <fn> = X instructions/call (...); baseline
#     <ref> = Y instructions/call; ratio fixed/double = Z".
# Every benchmark of the project is here: the fixed-point functions, the estimator, the drag,
# the per-pair update, the codec (frames per second), rattlemon live on vcan0 and in replay.
# The Cortex-M4 figures come from the target report (cmake --build --preset cortex-m4 --target
# report), whose drivers are the target harness's (tests/target).
if(NOT RATTLE_BENCH)
  return()
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/RattleBench.cmake)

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

add_executable(bench_est bench_est.c)
target_link_libraries(bench_est PRIVATE rattle rattle_ref rattle_bench_support m)
rattle_warnings(bench_est)
set(n 30000) # samples per run (BENCH_SAMPLES): the figures are per sample
rattle_add_callgrind_bench(est_push_1k_single bench_est rattle_est_push ${n}
                           BASELINE rattle_ref_est_push ${n} ARGS 1000 1)
rattle_add_callgrind_bench(est_push_1k_frame bench_est rattle_est_push ${n}
                           BASELINE rattle_ref_est_push ${n} ARGS 1000 3)
rattle_add_callgrind_bench(est_push_1k_batch bench_est rattle_est_push ${n}
                           BASELINE rattle_ref_est_push ${n} ARGS 1000 1000)
rattle_add_callgrind_bench(est_push_5k_batch bench_est rattle_est_push ${n}
                           BASELINE rattle_ref_est_push ${n} ARGS 5000 1000)
# per period: rattle_est_half_turn, which runs twice per period and closes the period at the
# wrap (rattle_est_period_end(), inlined into it at -O2 on x86: callgrind sees no call of it)
rattle_add_callgrind_bench(est_period_end bench_est rattle_est_half_turn 1000 ARGS 1000 period)

add_executable(bench_drag bench_drag.c)
target_link_libraries(bench_drag PRIVATE rattle rattle_ref rattle_bench_support)
rattle_warnings(bench_drag)
rattle_add_callgrind_bench(drag_torque bench_drag rattle_drag_torque 1000
                           BASELINE rattle_ref_drag_torque 1000 ARGS torque 1000)
rattle_add_callgrind_bench(drag_torque_prep bench_drag rattle_drag_torque_prep 1000
                           BASELINE rattle_ref_drag_torque 1000 ARGS prep 1000)
rattle_add_callgrind_bench(drag_cache_hit bench_drag rattle_drag_torque_cached 1000
                           BASELINE rattle_ref_drag_torque 1000 ARGS hit 1000)

# x86-64 instructions per full per-pair update (rattle_report_update: speeds, drag, Eq. 8, impact
# class and v_d, RMS, index, dB), with the double reference measured in the same run.
add_executable(bench_physics bench_physics.c)
target_link_libraries(bench_physics PRIVATE rattle rattle_ref rattle_bench_support)
rattle_warnings(bench_physics)
set(n 1000)
rattle_add_callgrind_bench(pair_update_kinematic bench_physics rattle_report_update ${n}
                           BASELINE rattle_ref_report_update ${n} ARGS kinematic ${n})
rattle_add_callgrind_bench(pair_update_paper bench_physics rattle_report_update ${n}
                           BASELINE rattle_ref_report_update ${n} ARGS paper ${n})
rattle_add_callgrind_bench(pair_update_rebound bench_physics rattle_report_update ${n}
                           BASELINE rattle_ref_report_update ${n} ARGS rebound ${n})
rattle_add_callgrind_bench(pair_update_drag_model bench_physics rattle_report_update ${n}
                           BASELINE rattle_ref_report_update ${n} ARGS model ${n})
rattle_add_callgrind_bench(gear_coef_init bench_physics rattle_gear_coef_init 100
                           BASELINE rattle_ref_gear_from_params 100 ARGS init 100)

# Codec: frames encoded and decoded per second of CPU.
add_executable(bench_codec bench_codec.c)
target_link_libraries(bench_codec PRIVATE rattle)
rattle_warnings(bench_codec)
add_test(NAME codec_bench COMMAND bench_codec)
set_tests_properties(codec_bench PROPERTIES LABELS bench)

# rattlemon: frames/s, latency p50/p99 and CPU use live on vcan0 (one VM boot), and frame
# handling in replay without a bus (frames per CPU second, instructions per frame).
add_test(NAME e2e_bench
         COMMAND ${PROJECT_SOURCE_DIR}/tests/e2e/e2e_vm.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/live ${CMAKE_CURRENT_SOURCE_DIR}/bench_live.sh)
set_tests_properties(e2e_bench PROPERTIES LABELS bench TIMEOUT 900 RESOURCE_LOCK rattle_vcan0)
add_test(NAME rattlemon_replay_bench
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_replay.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/replay)
set_tests_properties(rattlemon_replay_bench PROPERTIES LABELS bench TIMEOUT 600)
