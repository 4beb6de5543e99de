# Purity of lib/ (issue 2): scripts/check-purity.sh over librattle.a (symbols: no heap, float,
# libm, stdio, OS) and over lib/src + lib/include (no float/double, freestanding headers only).
# The self-test proves the check can fail: it must reject fixtures that call malloc, sqrt/puts,
# soft-float helpers (ARM cross compiler) and a source using double.
# The Cortex-M4 build runs the same script on its own librattle.a (tests/target/report.sh).
set(RATTLE_CHECK_PURITY ${PROJECT_SOURCE_DIR}/scripts/check-purity.sh)

add_test(NAME purity_lib COMMAND ${RATTLE_CHECK_PURITY} $<TARGET_FILE:rattle>)
set_tests_properties(purity_lib PROPERTIES LABELS unit)

# Fixtures: plain objects, deliberately impure; not linked into anything.
add_library(purity_fixture_heap OBJECT bad_heap.c)
add_library(purity_fixture_libm OBJECT bad_libm_stdio.c)
add_library(purity_fixture_good OBJECT good_int.c)
foreach(t purity_fixture_heap purity_fixture_libm purity_fixture_good)
  target_compile_options(${t} PRIVATE -fno-builtin -O1)
  rattle_warnings(${t})
endforeach()
add_test(NAME purity_selftest
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/selftest.sh ${RATTLE_CHECK_PURITY} ${CMAKE_C_COMPILER}
          $<TARGET_OBJECTS:purity_fixture_heap> $<TARGET_OBJECTS:purity_fixture_libm>
          $<TARGET_OBJECTS:purity_fixture_good> ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(purity_selftest PROPERTIES LABELS unit)
