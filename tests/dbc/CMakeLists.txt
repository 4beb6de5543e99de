# Third-party cross-check: candied (npm 2.2.0, pinned in package-lock.json; scripts/deps.sh runs
# `npm ci` here) loads can-dbc/rattle.dbc and decodes frames written by the C codec. A missing
# node stops the configure; a missing candied FAILS the test (never a skip).
add_executable(dbc_frames dbc_frames.c)
target_link_libraries(dbc_frames PRIVATE rattle)
rattle_warnings(dbc_frames)

find_program(RATTLE_NODE NAMES node nodejs REQUIRED)
add_test(NAME dbc_candied_crosscheck
         COMMAND ${RATTLE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck.js
                 ${PROJECT_SOURCE_DIR}/can-dbc/rattle.dbc $<TARGET_FILE:dbc_frames> 2000)
set_tests_properties(dbc_candied_crosscheck PROPERTIES LABELS unit)

# The strict DBC checker (tools/dbcgen/dbc.py) accepts rattle.dbc and rejects broken variants.
add_test(NAME dbc_parser_strict COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_dbc_parser.py)
# Worst-case bit-stuffed bus load at 500 kbit/s (docs/bus.md) must stay within the 15 % goal.
# Also: the exact stuffed length of real codec frames never exceeds the worst-case formula.
add_test(NAME dbc_busload_15pct
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/dbcgen/busload.py --max-load 15
                 --frames $<TARGET_FILE:dbc_frames>)
set_tests_properties(dbc_parser_strict dbc_busload_15pct PROPERTIES LABELS unit)

# Vd's range (0 .. 10.23 m/s since the Uncertain bit took its top bit) against the largest impact
# speed of rattle-sim's fidelity envelope: simulated, both library models, the double reference
# (400 points, seed 1; docs/bus.md). Label fidelity: it runs the simulator (about 15 s on 2 cores).
add_test(NAME dbc_vd_range
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/vd_range.py
                 $<TARGET_FILE:rattle-sim> --points 400 --seed 1 --jobs 2)
set_tests_properties(dbc_vd_range PROPERTIES LABELS fidelity PROCESSORS 2 TIMEOUT 300)
