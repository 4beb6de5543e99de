# Bus codec (lib/src/e2e_*.c, lib/src/codec_*.c): CRC vectors, the E2E Profile 2 receiver state
# machine, round-trip property tests of every message, every error path, and a check that the
# generated layout header still matches can-dbc/rattle.dbc.
if(TARGET cmocka::cmocka)
  set(RATTLE_CMOCKA cmocka::cmocka)
else()
  set(RATTLE_CMOCKA cmocka)
endif()

foreach(t test_codec_e2e test_codec_roundtrip test_codec_errors test_speed_seq)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE rattle ${RATTLE_CMOCKA} m)
  rattle_warnings(${t})
  string(REPLACE "test_" "" name ${t})
  add_test(NAME ${name} COMMAND ${t})
  set_tests_properties(${name} PROPERTIES LABELS unit)
endforeach()

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(RATTLE_PY ${Python3_EXECUTABLE})
else()
  set(RATTLE_PY python3) # fails (not skips) at test time if missing
endif()
add_test(NAME dbcgen_up_to_date
         COMMAND ${RATTLE_PY} ${PROJECT_SOURCE_DIR}/tools/dbcgen/dbcgen.py --check)
set_tests_properties(dbcgen_up_to_date PROPERTIES LABELS unit)

# tools/canlog (host helper library): unit tests, and can-utils' log2long reading our output.
if(TARGET rattle_canlog)
  add_executable(test_canlog test_canlog.c)
  target_link_libraries(test_canlog PRIVATE rattle_canlog ${RATTLE_CMOCKA})
  rattle_warnings(test_canlog)
  add_test(NAME canlog COMMAND test_canlog)
  add_test(NAME canlog_log2long
           COMMAND ${RATTLE_PY} ${CMAKE_CURRENT_SOURCE_DIR}/canlog_log2long.py
                   $<TARGET_FILE:test_canlog> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(canlog canlog_log2long PROPERTIES LABELS unit)
endif()

# Benchmark: figures only, never a timing pass/fail (label bench).
add_executable(bench_codec bench_codec.c)
target_link_libraries(bench_codec PRIVATE rattle)
rattle_warnings(bench_codec)
add_test(NAME codec_bench COMMAND bench_codec)
set_tests_properties(codec_bench PROPERTIES LABELS bench)
