# Physics unit tests (owner: physics): configuration errors (every field and reason), base
# radius, RMS factors, impact classes against analytic limits, report validity, CRC-32 and the
# calibration image, the monitor end to end with the estimator, and the portable 128-bit path
# (Cortex-M4) bit-identical to the host's __int128 path.
foreach(t gear impact report calib monitor portable)
  add_executable(test_physics_${t} test_${t}.c)
  target_link_libraries(test_physics_${t} PRIVATE rattle ${RATTLE_CMOCKA} m)
  target_link_libraries(test_physics_${t} PRIVATE rattle_ref)
  target_include_directories(test_physics_${t} PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
  rattle_warnings(test_physics_${t})
  add_test(NAME physics_${t} COMMAND test_physics_${t})
  set_tests_properties(physics_${t} PROPERTIES LABELS unit)
endforeach()
