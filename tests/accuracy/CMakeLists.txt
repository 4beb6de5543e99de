# Physics accuracy (owner: physics): the fixed-point gear coefficients, impact model and per-pair
# report against the double reference (ref/), >= 100 000 random cases over the documented
# envelope, plus the reference's own validation (brute-force free flight, numeric RMS integral).
# Prints max and p99 of every quantity and fails when a budget is exceeded.
add_executable(test_physics_accuracy test_physics_accuracy.c)
target_link_libraries(test_physics_accuracy PRIVATE rattle rattle_ref m)
rattle_warnings(test_physics_accuracy)
add_test(NAME physics_accuracy COMMAND test_physics_accuracy)
set_tests_properties(physics_accuracy PROPERTIES LABELS accuracy TIMEOUT 120)

add_executable(test_impact_nd_accuracy test_impact_nd_accuracy.c)
target_link_libraries(test_impact_nd_accuracy PRIVATE rattle rattle_ref m)
rattle_warnings(test_impact_nd_accuracy)
add_test(NAME impact_nd_accuracy COMMAND test_impact_nd_accuracy)
set_tests_properties(impact_nd_accuracy PROPERTIES LABELS accuracy TIMEOUT 120)

add_executable(test_rebound_accuracy test_rebound_accuracy.c)
target_link_libraries(test_rebound_accuracy PRIVATE rattle rattle_ref m)
# the committed cell bits (lib/src/impact_rebound_table.h) and their double cell selection
target_include_directories(test_rebound_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/lib/src
                           ${PROJECT_SOURCE_DIR}/tests/physics)
rattle_warnings(test_rebound_accuracy)
add_test(NAME rebound_accuracy COMMAND test_rebound_accuracy)
set_tests_properties(rebound_accuracy PROPERTIES LABELS accuracy TIMEOUT 300)
