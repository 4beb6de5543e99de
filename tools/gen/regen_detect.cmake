# ctest rebound_table_regen_detects: the regeneration check must be able to fail. Writes a copy of
# the committed table whose cell bits (rattle_rebound_uncertain) all claim "certain", runs the
# check on it with one (kappa, zeta) slice recomputed and requires the output to differ from the
# copy: the recomputed slice's irregular nodes must bring their cells' bits back.
# Variables: GEN (generator), TABLE (committed file), DIR (build dir for the files), SLICE ("K Z").
file(READ ${TABLE} t)
string(FIND "${t}" "rattle_rebound_uncertain[" decl)
if(decl EQUAL -1)
  message(FATAL_ERROR "${TABLE}: no rattle_rebound_uncertain table")
endif()
string(SUBSTRING "${t}" ${decl} -1 tail)
string(FIND "${tail}" "= {" open)
string(FIND "${tail}" "};" close)
math(EXPR body_start "${decl} + ${open} + 3")
math(EXPR body_len "${close} - ${open} - 3")
string(SUBSTRING "${t}" 0 ${body_start} head)
string(SUBSTRING "${t}" ${body_start} ${body_len} body)
math(EXPR rest_start "${body_start} + ${body_len}")
string(SUBSTRING "${t}" ${rest_start} -1 rest)
string(REGEX REPLACE "[0-9]+" "0" body "${body}")
set(tampered ${DIR}/impact_rebound_table_zero_bits.c)
file(WRITE ${tampered} "${head}${body}${rest}")
separate_arguments(slice UNIX_COMMAND "${SLICE}")
list(GET slice 0 k)
list(GET slice 1 z)
execute_process(COMMAND ${GEN} --check ${tampered} --slice ${k} ${z}
                        --out ${DIR}/impact_rebound_table_zero_bits_out.c RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gen_rebound_table failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${DIR}/impact_rebound_table_zero_bits_out.c
                        ${tampered} RESULT_VARIABLE diff)
if(diff EQUAL 0)
  message(FATAL_ERROR "the check reproduced a table whose cell bits were all cleared: it does not "
                      "verify the uncertain bits")
endif()
message(STATUS "cleared cell bits detected: slice ${SLICE} recomputed sets them again")
