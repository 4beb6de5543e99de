# Streaming estimator (lib/src/estimator_*.c): unit tests (every config field, API errors, every
# bad-sample status, gap -> resettle, private tables) and accuracy tests (fixed point vs the
# double twin in ref/; true amplitude on synthetic signals with quantization, noise, drift).

add_executable(test_est_unit test_est_unit.c)
target_link_libraries(test_est_unit PRIVATE rattle ${RATTLE_CMOCKA} m)
rattle_warnings(test_est_unit)
add_test(NAME estimator_unit COMMAND test_est_unit)
set_tests_properties(estimator_unit PROPERTIES LABELS unit)

foreach(t vs_ref synthetic orders)
  add_executable(test_est_${t} test_est_${t}.c)
  target_link_libraries(test_est_${t} PRIVATE rattle rattle_ref m)
  # optimized even in Debug builds: these sweep millions of samples through both estimators
  target_compile_options(test_est_${t} PRIVATE -O2)
  rattle_warnings(test_est_${t})
  add_test(NAME estimator_${t} COMMAND test_est_${t})
  set_tests_properties(estimator_${t} PROPERTIES LABELS accuracy)
endforeach()
