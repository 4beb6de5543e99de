# End-to-end tests of rattlemon over a real kernel CAN stack (label e2e), and its benchmarks
# (label bench, in tests/bench). Everything that needs vcan0 runs in ONE boot of tests/vm/canvm.sh (the host's
# vcan0 when its kernel has CAN); the checks then read the artifacts on the host. docs/e2e.md.

add_executable(rmon-gen rmon_gen.c ${PROJECT_SOURCE_DIR}/port/posix/can_socket.c)
target_include_directories(rmon-gen PRIVATE ${PROJECT_SOURCE_DIR}/port/posix)
target_link_libraries(rmon-gen PRIVATE rattle m)
rattle_warnings(rmon-gen)

# The soak's heartbeat: wake-up lateness of a normal process per CPU (VM stalls), measured apart
# from rattlemon.
find_package(Threads REQUIRED)
add_executable(vm-stall vm_stall.c)
target_link_libraries(vm-stall PRIVATE Threads::Threads)
rattle_warnings(vm-stall)

add_executable(rmon-decode rmon_decode.c)
target_link_libraries(rmon-decode PRIVATE rattlemon_app)
rattle_warnings(rmon-decode)

# rattlemon's frame handling without a socket (label unit: runs everywhere, also in coverage).
add_executable(test_rmon_app test_rmon_app.c)
target_link_libraries(test_rmon_app PRIVATE rattlemon_app m)
rattle_warnings(test_rmon_app)
add_test(NAME rmon_app_faults COMMAND test_rmon_app ${PROJECT_SOURCE_DIR}/examples/table1.ini)
set_tests_properties(rmon_app_faults PROPERTIES LABELS unit)

set(RMON_PY ${Python3_EXECUTABLE})
set(RMON_E2E_OUT ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
add_test(NAME e2e_vm_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e_vm.sh ${CMAKE_BINARY_DIR} ${RMON_E2E_OUT})
# RESOURCE_LOCK: on a host with CAN both use the real vcan0 (the link tests delete it).
set_tests_properties(e2e_vm_run PROPERTIES LABELS e2e FIXTURES_SETUP rmon_e2e TIMEOUT 900
                     RESOURCE_LOCK rattle_vcan0)
set(RMON_E2E_CHECKS faults link nominal interop)
# Phase D runs rattlemon under valgrind memcheck: not in ASan builds, which valgrind cannot run
# (the sanitize preset checks the same run with ASan + UBSan instead).
if(NOT RATTLE_SANITIZE AND NOT RATTLE_FUZZ)
  set_tests_properties(e2e_vm_run PROPERTIES
                       ENVIRONMENT "RATTLE_E2E_PHASES=faults link nominal memcheck")
  list(APPEND RMON_E2E_CHECKS memcheck)
endif()
foreach(check ${RMON_E2E_CHECKS})
  add_test(NAME e2e_${check}
           COMMAND ${RMON_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_e2e.py ${check} ${RMON_E2E_OUT}
                   ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(e2e_${check} PROPERTIES LABELS e2e FIXTURES_REQUIRED rmon_e2e)
endforeach()

# Soak of the live path (60 s; the 10-minute run: tests/e2e/soak_vm.sh BUILD OUT 600; what the
# check prints: docs/reports/soak.txt, scripts/reports.sh soak; docs/hardening.md): 3x the nominal frame rate, random faults of every kind, link down/up and
# delete/re-create; every counter as the bus delivered it, RSS and fds flat, no update late by
# more than one period unless a measured VM stall covers it. One VM boot + 60 s (about 2 min).
# Not in the sanitize preset: its e2e run already covers the live path with ASan + UBSan, and a
# second soak boot there would add about 2 min to a CI that must stay under ~25 min.
if(NOT RATTLE_SANITIZE)
  add_test(NAME e2e_soak
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/soak_vm.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/soak 60)
  set_tests_properties(e2e_soak PROPERTIES LABELS e2e TIMEOUT 600 RESOURCE_LOCK rattle_vcan0)
endif()
