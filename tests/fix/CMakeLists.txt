# Fixed-point math (lib/src/fix_*.c): unit tests (edge cases, saturation, every error code,
# exact-rounding properties checked with 128-bit integers) and the accuracy sweep against the
# double reference (ref/ref_fix.c), which prints max and p99 errors per function.

add_executable(test_fix_unit test_fix_unit.c)
target_link_libraries(test_fix_unit PRIVATE rattle ${RATTLE_CMOCKA})
rattle_warnings(test_fix_unit)
add_test(NAME fix_unit COMMAND test_fix_unit)
set_tests_properties(fix_unit PROPERTIES LABELS unit)

add_executable(test_fix_accuracy test_fix_accuracy.c)
target_link_libraries(test_fix_accuracy PRIVATE rattle rattle_ref m)
rattle_warnings(test_fix_accuracy)
add_test(NAME fix_accuracy COMMAND test_fix_accuracy)
set_tests_properties(fix_accuracy PROPERTIES LABELS accuracy)
