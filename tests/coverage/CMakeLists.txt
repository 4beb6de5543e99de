# Coverage completion (owner: covtests): unit tests that reach, through the public API, the
# error and saturation paths the area tests leave out, each asserting the documented behaviour.
foreach(t drag codec calib e2e)
  add_executable(test_cov_${t} test_cov_${t}.c)
  target_link_libraries(test_cov_${t} PRIVATE rattle rattle_ref ${RATTLE_CMOCKA} m)
  rattle_warnings(test_cov_${t})
  add_test(NAME coverage_${t} COMMAND test_cov_${t})
  set_tests_properties(coverage_${t} PROPERTIES LABELS unit)
endforeach()
