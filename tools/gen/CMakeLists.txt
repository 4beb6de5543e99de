# Table generators (host only; their output is committed under lib/src).
add_executable(gen_rebound_table gen_rebound_table.c)
target_link_libraries(gen_rebound_table PRIVATE rattle_ref m)
rattle_warnings(gen_rebound_table)
target_compile_options(gen_rebound_table PRIVATE -O2)
# The committed rebound table equals the generator's output: three (kappa, zeta) slices of the
# 99 recomputed (small, middle, large contact duration and damping), the rest read back.
add_test(NAME rebound_table_regen
  COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:gen_rebound_table>
          -DTABLE=${PROJECT_SOURCE_DIR}/lib/src/impact_rebound_table.c
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/impact_rebound_table.c
          "-DSLICES=0 0 4 5 8 10"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/regen_check.cmake)
set_tests_properties(rebound_table_regen PROPERTIES LABELS "unit;accuracy" PROCESSORS 2
                     TIMEOUT 300)
# ... and that check fails on a table whose uncertain-cell bits were cleared (one slice, ~5 s)
add_test(NAME rebound_table_regen_detects
  COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:gen_rebound_table>
          -DTABLE=${PROJECT_SOURCE_DIR}/lib/src/impact_rebound_table.c
          -DDIR=${CMAKE_CURRENT_BINARY_DIR} "-DSLICE=0 0"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/regen_detect.cmake)
set_tests_properties(rebound_table_regen_detects PROPERTIES LABELS "unit;accuracy" TIMEOUT 120)
add_executable(gen_class_boundary gen_class_boundary.c)
target_link_libraries(gen_class_boundary PRIVATE rattle_ref m)
rattle_warnings(gen_class_boundary)
target_compile_options(gen_class_boundary PRIVATE -O2)
# The committed class boundary equals the generator's output byte for byte (all nodes, ~1 s).
add_test(NAME class_table_regen
  COMMAND sh -c "$<TARGET_FILE:gen_class_boundary> > class_table.c && cmp class_table.c ${PROJECT_SOURCE_DIR}/lib/src/impact_class_table.c"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(class_table_regen PROPERTIES LABELS "unit;accuracy")
