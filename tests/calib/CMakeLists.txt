# rattle-calib and the gearbox INI loader: every bad-file error kind (one file each under bad/),
# the report of the shipped examples, and the emitted calibration C (compiles, verifies its CRC,
# rejects a corrupted byte, is the image rattle_conf_to_calib builds, agrees with ref/).

file(GLOB RATTLE_CALIB_BAD CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bad/*.ini)
foreach(ini ${RATTLE_CALIB_BAD})
  get_filename_component(kind ${ini} NAME_WE)
  add_test(NAME calib_bad_${kind}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:rattle-calib> -DINI=${ini}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad.cmake)
  set_tests_properties(calib_bad_${kind} PROPERTIES LABELS unit)
endforeach()

add_test(NAME calib_missing_file COMMAND rattle-calib ${CMAKE_CURRENT_SOURCE_DIR}/bad/no-such-file.ini)
set_tests_properties(calib_missing_file PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME calib_usage COMMAND rattle-calib --no-such-option)
set_tests_properties(calib_usage PROPERTIES LABELS unit WILL_FAIL TRUE)

# The shipped examples load and report (content is checked by the emit test below).
foreach(ex table1 five-speed)
  add_test(NAME calib_report_${ex} COMMAND rattle-calib ${PROJECT_SOURCE_DIR}/examples/${ex}.ini)
  set_tests_properties(calib_report_${ex} PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "Eq. 8 threshold.*ECU [(]lib, fixed point.*sensitivity")
endforeach()

# Command-line overrides of the operating point reach the report; an unwritable output fails.
add_test(NAME calib_override
         COMMAND rattle-calib --oil-temp 20 --speed 100 --delta 5 ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(calib_override PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "idle 100.00 rad/s.*[+]- 5.00 rad/s.*report at 20.0 degC.*20.0 degC: nu")
# The ECU's uncertain flag (RATTLE_REPORT_S_UNCERTAIN) reaches the summary row, not only the
# pair block: at 150 rad/s +- 4 Table 1's rebound cell is irregular; at the file's idle it is not.
# Both runs also check (summary_ecu.sh) that the summary row shows the ECU's fixed-point RMS and
# its difference beside the double reference, the figures of the pair block's ECU line.
add_test(NAME calib_summary_uncertain
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/summary_ecu.sh $<TARGET_FILE:rattle-calib>
                 --speed 150 --delta 4 ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(calib_summary_uncertain PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "ECU [(]lib[^\n]*\n *uncertain [(]irregular.*== summary[^\n]*\n[^\n]*\n[^\n]*\n[^\n]*dB\n  main [^\n]* uncertain\n.*ok   1 summary rows"
  FAIL_REGULAR_EXPRESSION "FAIL ")
add_test(NAME calib_summary_certain
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/summary_ecu.sh $<TARGET_FILE:rattle-calib>
                 ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(calib_summary_certain PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "dB\n  main [^\n]*[0-9]\n.*ok   1 summary rows"
  FAIL_REGULAR_EXPRESSION "ECU [(]lib[^\n]*\n *uncertain|dB\n  main [^\n]* uncertain|FAIL ")
# An operating point outside the envelope: the message names the value, where it came from and the
# bound it violates (an override, or the file's key it is checked against), exit 2.
add_test(NAME calib_override_bad
         COMMAND sh -c "\"$0\" --oil-temp 200 \"$1\" 2>&1; echo \"rc=$?\""
                 $<TARGET_FILE:rattle-calib> ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(calib_override_bad PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--oil-temp 200 degC outside the envelope: oil -20 [.][.] 120 degC\nrc=2")
add_test(NAME calib_override_delta_above_speed
         COMMAND sh -c "\"$0\" --speed 5 \"$1\" 2>&1; echo \"rc=$?\""
                 $<TARGET_FILE:rattle-calib> ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(calib_override_delta_above_speed PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "[[]engine[]] idle_delta 12.57 rad/s outside the envelope: 0 <= delta < speed [(]--speed 5 rad/s[)]\nrc=2")
# --version: the project's version, as rattlemon and rattle-analyze print it
add_test(NAME calib_version COMMAND rattle-calib --version)
set_tests_properties(calib_version PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "^rattle-calib ${PROJECT_VERSION}\n$")
# an operating point the ECU's estimator cannot measure (above [sensor] speed_max 400 rad/s; 800
# rpm typed as rad/s) is refused as the INI's idle_speed is, not reported
add_test(NAME calib_override_outside_sensor
         COMMAND sh -c "\"$0\" --speed 800 \"$1\" 2>&1; echo \"rc=$?\""
                 $<TARGET_FILE:rattle-calib> ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(calib_override_outside_sensor PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "table1.ini: --speed 800 rad/s is outside the sensor range [[]sensor[]] speed_min 10 .. speed_max 400 rad/s.*rc=2")
add_test(NAME calib_emit_unwritable
         COMMAND rattle-calib --emit-c /nonexistent-dir/x.c ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(calib_emit_unwritable PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME calib_bad_symbol
         COMMAND rattle-calib --emit-c x.c --symbol 9bad ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(calib_bad_symbol PROPERTIES LABELS unit WILL_FAIL TRUE)

# Loader unit test (no tool involved).
add_executable(test_conf_load test_conf_load.c)
target_link_libraries(test_conf_load PRIVATE rattle_conf rattle_ref rattle ${RATTLE_CMOCKA} m)
target_compile_definitions(test_conf_load PRIVATE
  RATTLE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
rattle_warnings(test_conf_load)
add_test(NAME conf_load COMMAND test_conf_load)
set_tests_properties(conf_load PROPERTIES LABELS unit)

# Loader and conversion error paths, diagnostics text (temporary files written by the test;
# inih's ini_parse_stream wrapped at link time so that one test can make it fail).
add_executable(test_conf_paths test_conf_paths.c)
target_link_libraries(test_conf_paths PRIVATE rattle_conf rattle_ref rattle ${RATTLE_CMOCKA} m)
target_link_options(test_conf_paths PRIVATE -Wl,--wrap=ini_parse_stream)
rattle_warnings(test_conf_paths)
add_test(NAME conf_paths COMMAND test_conf_paths)
set_tests_properties(conf_paths PROPERTIES LABELS unit)

# rattle-calib's design figures (on ref/) against their formulas and a numerical integral.
add_executable(test_calib_eval test_calib_eval.c ${PROJECT_SOURCE_DIR}/tools/rattle-calib/calib_eval.c)
target_include_directories(test_calib_eval PRIVATE ${PROJECT_SOURCE_DIR}/tools/rattle-calib)
target_link_libraries(test_calib_eval PRIVATE rattle_ref rattle ${RATTLE_CMOCKA} m)
rattle_warnings(test_calib_eval)
add_test(NAME calib_eval COMMAND test_calib_eval)
set_tests_properties(calib_eval PROPERTIES LABELS unit)

# Emitted calibration, generated at build time from the examples and verified by the library.
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources)
foreach(ini ${PROJECT_SOURCE_DIR}/examples/table1.ini ${PROJECT_SOURCE_DIR}/examples/five-speed.ini
    ${CMAKE_CURRENT_SOURCE_DIR}/hostile-names.ini)
  get_filename_component(ex ${ini} NAME_WE)
  string(REPLACE "-" "_" sym "calib_${ex}")
  add_custom_command(OUTPUT ${gen_dir}/${sym}.c
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND rattle-calib --emit-c ${gen_dir}/${sym}.c --symbol ${sym} ${ini}
    DEPENDS rattle-calib ${ini}
    COMMENT "rattle-calib --emit-c ${ex}.ini")
  list(APPEND gen_sources ${gen_dir}/${sym}.c)
endforeach()
add_executable(test_calib_emit test_calib_emit.c ${gen_sources})
target_link_libraries(test_calib_emit PRIVATE rattle_conf rattle_ref rattle ${RATTLE_CMOCKA} m)
target_compile_definitions(test_calib_emit PRIVATE
  RATTLE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  RATTLE_HOSTILE_INI="${CMAKE_CURRENT_SOURCE_DIR}/hostile-names.ini")
rattle_warnings(test_calib_emit)
add_test(NAME calib_emit COMMAND test_calib_emit)
set_tests_properties(calib_emit PROPERTIES LABELS "unit;accuracy")
