# Drag (lib/src/drag_*.c, lib/src/oil_viscosity.c): unit tests (every field's check, input
# envelope, limits, constant mode, cache) and accuracy against ref/ref_drag.c.

add_executable(test_drag_unit test_drag_unit.c)
target_link_libraries(test_drag_unit PRIVATE rattle rattle_ref ${RATTLE_CMOCKA} m)
rattle_warnings(test_drag_unit)
add_test(NAME drag_unit COMMAND test_drag_unit)
set_tests_properties(drag_unit PROPERTIES LABELS unit)

add_executable(test_drag_accuracy test_drag_accuracy.c)
target_link_libraries(test_drag_accuracy PRIVATE rattle rattle_ref m)
rattle_warnings(test_drag_accuracy)
add_test(NAME drag_accuracy COMMAND test_drag_accuracy)
set_tests_properties(drag_accuracy PROPERTIES LABELS accuracy)
