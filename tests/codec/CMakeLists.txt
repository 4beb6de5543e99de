# Bus codec (lib/src/e2e_*.c, lib/src/codec_*.c): CRC vectors, the E2E Profile 2 receiver state
# machine, round-trip property tests of every message, every error path, and a check that the
# generated layout header still matches can-dbc/rattle.dbc.

foreach(t test_codec_e2e test_codec_roundtrip test_codec_errors test_speed_seq)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE rattle ${RATTLE_CMOCKA} m)
  rattle_warnings(${t})
  string(REPLACE "test_" "" name ${t})
  add_test(NAME ${name} COMMAND ${t})
  set_tests_properties(${name} PROPERTIES LABELS unit)
endforeach()

add_test(NAME dbcgen_up_to_date
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/dbcgen/dbcgen.py --check)
set_tests_properties(dbcgen_up_to_date PROPERTIES LABELS unit)

# port/posix/canlog.c (rattlemon's candump text parser): unit tests, and can-utils' log2long reading our output.
add_executable(test_canlog test_canlog.c)
target_link_libraries(test_canlog PRIVATE rattlemon_app ${RATTLE_CMOCKA})
rattle_warnings(test_canlog)
add_test(NAME canlog COMMAND test_canlog)
add_test(NAME canlog_log2long
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/canlog_log2long.py
                 $<TARGET_FILE:test_canlog> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(canlog canlog_log2long PROPERTIES LABELS unit)
