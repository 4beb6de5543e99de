# The "severity uncertain" flag in every readout (issue 11): rattlemon's live readout, --text and
# --json, rattle-analyze's updates.csv, statistics and summary, rattle-calib's ECU line, all with
# messages the codec made from fabricated reports (nothing in lib sets the flag yet); then the
# demo's estimate-vs-truth block over the summaries that test wrote; also rattle-analyze's reason
# for a pair without any valid update. Label unit, well under 1 s.
add_executable(test_readout_uncertain test_readout_uncertain.c readout_app.c
  ${PROJECT_SOURCE_DIR}/port/posix/analyze/ran_updates.c
  ${PROJECT_SOURCE_DIR}/tools/rattle-calib/calib_report.c
  ${PROJECT_SOURCE_DIR}/tools/rattle-calib/calib_eval.c)
target_include_directories(test_readout_uncertain PRIVATE ${PROJECT_SOURCE_DIR}/port/posix/analyze
  ${PROJECT_SOURCE_DIR}/tools/rattle-calib)
target_link_libraries(test_readout_uncertain PRIVATE rattlemon_app rattle_conf rattle_ref rattle
  ${RATTLE_CMOCKA} m)
rattle_warnings(test_readout_uncertain)
set(RATTLE_READOUT_OUT ${CMAKE_CURRENT_BINARY_DIR}/demo)
add_test(NAME readout_uncertain
         COMMAND sh -c "rm -rf '${RATTLE_READOUT_OUT}' && \"$0\" \"$1\" '${RATTLE_READOUT_OUT}'"
                 $<TARGET_FILE:test_readout_uncertain> ${PROJECT_SOURCE_DIR}/examples/five-speed.ini)
set_tests_properties(readout_uncertain PROPERTIES LABELS unit FIXTURES_SETUP readout_summaries)
add_test(NAME readout_demo_compare
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_compare.sh ${PROJECT_SOURCE_DIR}
                 ${RATTLE_READOUT_OUT} ${PROJECT_SOURCE_DIR}/examples/five-speed.ini)
set_tests_properties(readout_demo_compare PROPERTIES LABELS unit FIXTURES_REQUIRED readout_summaries
                     FAIL_REGULAR_EXPRESSION "^FAIL ")
# rattlemon --text names the reason of a pair's invalid status (an input stale, else the pair
# report's reason bit). Label unit, well under 1 s.
add_executable(test_text_invalid test_text_invalid.c readout_app.c)
target_link_libraries(test_text_invalid PRIVATE rattlemon_app rattle_conf rattle ${RATTLE_CMOCKA} m)
rattle_warnings(test_text_invalid)
add_test(NAME readout_text_invalid
         COMMAND test_text_invalid ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(readout_text_invalid PROPERTIES LABELS unit)
# Every key rattlemon --json prints is in docs/daemon.md's JSON table (a replay of a rattle-sim
# recording; about 1 s).
add_test(NAME readout_json_keys_documented
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/json_keys_documented.py
                 $<TARGET_FILE:rattle-sim> $<TARGET_FILE:rattlemon> ${PROJECT_SOURCE_DIR})
set_tests_properties(readout_json_keys_documented PROPERTIES LABELS unit TIMEOUT 60)
# The demo stops rattlemon at rattle-sim's bus line, not at its exit (scripts/demo.sh
# stop_at_bus_line; a 2 s simulation and a 3 s fake writer, about 4 s).
add_test(NAME readout_demo_stop
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_stop.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:rattle-sim> ${CMAKE_CURRENT_BINARY_DIR}/demo_stop)
set_tests_properties(readout_demo_stop PROPERTIES LABELS unit TIMEOUT 60 FAIL_REGULAR_EXPRESSION "^FAIL ")
# rattlemon --json and rattle-analyze's updates.csv print each decoded wire value with the
# decimals of its DBC factor, exactly (every raw value of every signal through the library codec),
# and the RMS with the fewest significant digits that give every RmsLevel back. Label unit, < 1 s.
add_executable(test_wire_format test_wire_format.c)
target_link_libraries(test_wire_format PRIVATE rattlemon_app rattle ${RATTLE_CMOCKA} m)
rattle_warnings(test_wire_format)
add_test(NAME readout_wire_format
         COMMAND test_wire_format ${PROJECT_SOURCE_DIR}/can-dbc/rattle.dbc)
set_tests_properties(readout_wire_format PROPERTIES LABELS unit)
# rattlemon --json against the third-party DBC decode (candied) of the frames it sent: equal
# within 1e-9, not within a Q16 tail (a replay of a 1 s rattle-sim recording; about 1 s).
find_program(RATTLE_NODE NAMES node nodejs REQUIRED)
add_test(NAME readout_json_candied
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/json_vs_candied.py
                 $<TARGET_FILE:rattle-sim> $<TARGET_FILE:rattlemon> ${RATTLE_NODE}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(readout_json_candied PROPERTIES LABELS unit TIMEOUT 60
                     FAIL_REGULAR_EXPRESSION "FAIL ")
# rattlemon -i on a kernel without SocketCAN prints nothing on stdout (exit 3). Skipped where the
# kernel has SocketCAN. Label unit, well under 1 s.
add_test(NAME readout_no_socketcan
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_no_socketcan.sh $<TARGET_FILE:rattlemon>
                 ${PROJECT_SOURCE_DIR}/examples/table1.ini ${CMAKE_CURRENT_BINARY_DIR}/no_socketcan)
set_tests_properties(readout_no_socketcan PROPERTIES LABELS unit SKIP_RETURN_CODE 77
                     FAIL_REGULAR_EXPRESSION "^FAIL ")
