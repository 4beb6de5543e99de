# Plant simulator (host-sim): closed forms, convergence, scenarios, sensor, sweep CSV, bus log.

add_executable(test_sim_unit test_sim_unit.c)
target_link_libraries(test_sim_unit PRIVATE rattle_sim_core ${RATTLE_CMOCKA})
rattle_warnings(test_sim_unit)
add_test(NAME sim_unit COMMAND test_sim_unit)
set_tests_properties(sim_unit PROPERTIES LABELS unit)

add_executable(test_sim_outputs test_sim_outputs.c)
target_link_libraries(test_sim_outputs PRIVATE rattle_sim_core ${RATTLE_CMOCKA})
target_compile_definitions(test_sim_outputs PRIVATE
  RATTLE_SIM_TEST_SCENARIO="${PROJECT_SOURCE_DIR}/host-sim/scenarios/table1.ini"
  RATTLE_SIM_TEST_DRIVELINE="${PROJECT_SOURCE_DIR}/host-sim/scenarios/driveline.ini"
  RATTLE_SIM_TEST_EXE="$<TARGET_FILE:rattle-sim>")
rattle_warnings(test_sim_outputs)
add_test(NAME sim_outputs COMMAND test_sim_outputs)
set_tests_properties(sim_outputs PROPERTIES LABELS unit)

# The fast number formats of the simulator's outputs against snprintf (random and edge values).
add_executable(test_sim_numfmt test_sim_numfmt.c)
target_link_libraries(test_sim_numfmt PRIVATE rattle_sim_core ${RATTLE_CMOCKA})
rattle_warnings(test_sim_numfmt)
add_test(NAME sim_numfmt COMMAND test_sim_numfmt)
set_tests_properties(sim_numfmt PROPERTIES LABELS unit)
# The severity with a harmonic of the firing order in the speed: the estimator's delta_omega is
# asserted, the single-order model's error against the truth printed (docs/physics.md section 10),
# every update flagged uncertain for the harmonics; a single-order scenario is not.
add_test(NAME sim_two_orders_severity
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/two_orders.sh $<TARGET_FILE:rattle-sim>
          $<TARGET_FILE:rattle-analyze> ${PROJECT_SOURCE_DIR}/host-sim/scenarios/two_orders.ini
          ${PROJECT_SOURCE_DIR}/examples/table1.ini ${PROJECT_SOURCE_DIR}/host-sim/scenarios/table1.ini)
set_tests_properties(sim_two_orders_severity PROPERTIES LABELS unit TIMEOUT 120)
# validate.csv's uncertain column, the flag on the printed rebound misses and the summary's count
# agree case by case (full grid, about 1.5 s).
add_test(NAME sim_validate_uncertain
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/validate_uncertain.py $<TARGET_FILE:rattle-sim>)
set_tests_properties(sim_validate_uncertain PROPERTIES LABELS unit TIMEOUT 60)
