# Edge input (lib/src/edge_*.c, issue 14): unit tests (configuration, API, every bad edge stream
# with its state and counter, pitch learning) and accuracy against the truth of a toothed-wheel
# model and the double twin (ref/ref_edge.c). The wheel model (edge_wheel.h) drives rattle-sim's
# wheel (host-sim/wheel.c, rattle_sim_core): one edge-crossing code for the simulator and tests.
add_executable(test_edge_unit test_edge_unit.c)
target_link_libraries(test_edge_unit PRIVATE rattle rattle_sim_core ${RATTLE_CMOCKA} m)
rattle_warnings(test_edge_unit)
add_test(NAME edge_unit COMMAND test_edge_unit)
set_tests_properties(edge_unit PROPERTIES LABELS unit)

add_executable(test_edge_accuracy test_edge_accuracy.c)
target_link_libraries(test_edge_accuracy PRIVATE rattle rattle_ref rattle_sim_core m)
target_compile_options(test_edge_accuracy PRIVATE -O2)
rattle_warnings(test_edge_accuracy)
# four parts, run in parallel: before learning, after learning, refusal of a chirp, the
# harmonics ratio (part 4, fast)
foreach(part 1 2 3 4)
  add_test(NAME edge_accuracy_${part} COMMAND test_edge_accuracy ${part})
  set_tests_properties(edge_accuracy_${part} PROPERTIES LABELS accuracy)
endforeach()

add_executable(test_edge_guards test_edge_guards.c)
target_include_directories(test_edge_guards PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(test_edge_guards PRIVATE rattle ${RATTLE_CMOCKA} m)
rattle_warnings(test_edge_guards)
add_test(NAME edge_guards COMMAND test_edge_guards)
set_tests_properties(edge_guards PROPERTIES LABELS unit)

# The monitor and the bus node fed from edges (rattle_monitor_use_edges, rattle_node_use_edges).
add_executable(test_edge_monitor test_edge_monitor.c)
target_include_directories(test_edge_monitor PRIVATE ${PROJECT_SOURCE_DIR}/tests/physics)
target_link_libraries(test_edge_monitor PRIVATE rattle rattle_sim_core ${RATTLE_CMOCKA} m)
rattle_warnings(test_edge_monitor)
add_test(NAME edge_monitor COMMAND test_edge_monitor)
set_tests_properties(edge_monitor PROPERTIES LABELS unit)

# The double twin against the fixed-point input through lost-edge holes (rattle_edge_lost()).
add_executable(test_edge_twin test_edge_twin.c)
target_link_libraries(test_edge_twin PRIVATE rattle rattle_ref rattle_sim_core ${RATTLE_CMOCKA} m)
rattle_warnings(test_edge_twin)
add_test(NAME edge_twin COMMAND test_edge_twin)
set_tests_properties(edge_twin PROPERTIES LABELS unit)
