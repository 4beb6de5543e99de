# Third-party cross-check: candied (npm 2.2.0, pinned in package-lock.json; scripts/deps.sh runs
# `npm ci` here) loads can-dbc/rattle.dbc and decodes frames written by the C codec. Missing node
# or candied FAILS the test (never a skip).
add_executable(dbc_frames dbc_frames.c)
target_link_libraries(dbc_frames PRIVATE rattle)
rattle_warnings(dbc_frames)

find_program(RATTLE_NODE NAMES node nodejs)
if(NOT RATTLE_NODE)
  set(RATTLE_NODE node) # not found: the test fails with "Could not find executable node"
endif()
add_test(NAME dbc_candied_crosscheck
         COMMAND ${RATTLE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/crosscheck.js
                 ${PROJECT_SOURCE_DIR}/can-dbc/rattle.dbc $<TARGET_FILE:dbc_frames> 2000)
set_tests_properties(dbc_candied_crosscheck PROPERTIES LABELS unit)
