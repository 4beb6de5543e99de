# rattle-analyze against signals it did not generate (docs/independent.md): speed CSVs and tooth
# edges from tests/independent/gen_signals.py (numpy, closed form), every valid update's omega_m
# and delta_omega against the analytic truth, and the harmonics flag. About 2 s.
add_test(NAME independent_analyze
         COMMAND ${RATTLE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_independent.py
                 $<TARGET_FILE:rattle-analyze> ${PROJECT_SOURCE_DIR}/examples/table1.ini
                 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(independent_analyze PROPERTIES LABELS "accuracy;independent" TIMEOUT 120)
