# Edge input (lib/src/edge_*.c, issue 14): unit tests (configuration, API, every bad edge stream
# with its state and counter, pitch learning) and accuracy against the truth of a toothed-wheel
# model and the double twin (ref/ref_edge.c).
add_executable(test_edge_unit test_edge_unit.c)
target_link_libraries(test_edge_unit PRIVATE rattle ${RATTLE_CMOCKA} m)
rattle_warnings(test_edge_unit)
add_test(NAME edge_unit COMMAND test_edge_unit)
set_tests_properties(edge_unit PROPERTIES LABELS unit)

add_executable(test_edge_accuracy test_edge_accuracy.c)
target_link_libraries(test_edge_accuracy PRIVATE rattle rattle_ref m)
target_compile_options(test_edge_accuracy PRIVATE -O2)
rattle_warnings(test_edge_accuracy)
# three parts, run in parallel: before learning, after learning, refusal of a chirp
foreach(part 1 2 3)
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
target_link_libraries(test_edge_monitor PRIVATE rattle ${RATTLE_CMOCKA} m)
rattle_warnings(test_edge_monitor)
add_test(NAME edge_monitor COMMAND test_edge_monitor)
set_tests_properties(edge_monitor PROPERTIES LABELS unit)
