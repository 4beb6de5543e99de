# ctest rebound_table_regen: recompute some (kappa, zeta) slices of the rebound table with the
# generator, take the other nodes from the committed file, write the whole file into the build dir
# and require it to equal the committed lib/src/impact_rebound_table.c byte for byte (the committed
# table is the generator's output: format, window coefficients and the recomputed slices).
# Variables: GEN (generator), TABLE (committed file), OUT (file to write), SLICES (list "K Z ...").
separate_arguments(slice_args UNIX_COMMAND "${SLICES}")
set(args)
list(LENGTH slice_args n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET slice_args ${i} k)
  list(GET slice_args ${j} z)
  list(APPEND args --slice ${k} ${z})
endforeach()
execute_process(COMMAND ${GEN} --check ${TABLE} ${args} --out ${OUT} --jobs 2 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gen_rebound_table failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${TABLE} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "${OUT} differs from the committed ${TABLE}: regenerate it "
                      "(gen_rebound_table --jobs 2 > lib/src/impact_rebound_table.c)")
endif()
message(STATUS "regenerated slices (${SLICES}) equal the committed table byte for byte")
