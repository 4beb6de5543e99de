# rattle-analyze against signals it did not generate (docs/independent.md): speed CSVs and tooth
# edges from tests/independent/gen_signals.py (numpy, closed form), every valid update's omega_m
# and delta_omega against the analytic truth, and the harmonics flag. About 2 s.
add_test(NAME independent_analyze
         COMMAND ${RATTLE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_independent.py
                 $<TARGET_FILE:rattle-analyze> ${PROJECT_SOURCE_DIR}/examples/table1.ini
                 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(independent_analyze PROPERTIES LABELS "accuracy;independent" TIMEOUT 120)

# Independent plant check (docs/simulation.md, "Independent check"): rattle-sim's simulated truth,
# the reference of the fidelity test, against tests/independent/plant.py, a second simulation of
# the same plant written from the model's definitions in Python (floats, scipy's brentq):
# a generic Dormand-Prince 5(4) integrator with located contact events, no code or closed form of
# host-sim. 30 points of `rattle-sim fidelity --seed 1` at the fidelity test's 40 + 160 periods;
# every point is printed with its parameters, both results and the difference. Asserted (fixed in
# plant.py before the first comparison): steady points within 2.5 % in v_d and RMS (issue 11's
# figure) with the same class; irregular and start-sensitive points in the mean over 8 starts,
# within 4 standard deviations of the difference (at least 2.5 %). About 40 s of CPU, 2 workers.
# Not run in the sanitize and coverage builds: its cost is the Python plant, which they do not
# change (rattle-sim's fidelity run is checked under the sanitizers by the fidelity tests).
if(NOT RATTLE_SANITIZE AND NOT RATTLE_COVERAGE)
  add_test(NAME independent_plant
    COMMAND ${RATTLE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plant.py --sim $<TARGET_FILE:rattle-sim>
            --points 30 --seed 1 --settle 40 --periods 160 --jobs 2 --check)
  set_tests_properties(independent_plant PROPERTIES LABELS "accuracy;independent" PROCESSORS 2
                       TIMEOUT 300)
endif()
