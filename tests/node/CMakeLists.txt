# The lib bus node (lib/src/node_*.c, rattle/node.h) on its own: routing, one counter per unused
# frame, E2E and sequence, staleness, the schedule across the 32-bit clock's wrap, the published
# messages against the frames sent, the contract's non-rattling pair. Gearboxes from the INI
# loader (host only).
add_executable(test_node test_node.c)
target_link_libraries(test_node PRIVATE rattle rattle_conf m)
rattle_warnings(test_node)
add_test(NAME node_unit COMMAND test_node ${PROJECT_SOURCE_DIR}/examples/table1.ini
  ${PROJECT_SOURCE_DIR}/tests/target/replay/contract.ini)
set_tests_properties(node_unit PROPERTIES LABELS unit)
