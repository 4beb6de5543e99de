# End-to-end tests of rattlemon over a real kernel CAN stack (label e2e), and its benchmarks
# (label bench). Everything that needs vcan0 runs in ONE boot of tests/vm/canvm.sh (the host's
# vcan0 when its kernel has CAN); the checks then read the artifacts on the host. docs/e2e.md.
if(NOT TARGET rattlemon)
  return()
endif()

add_executable(rmon-gen rmon_gen.c ${PROJECT_SOURCE_DIR}/port/posix/can_socket.c)
target_include_directories(rmon-gen PRIVATE ${PROJECT_SOURCE_DIR}/port/posix)
target_link_libraries(rmon-gen PRIVATE rattle m)
rattle_warnings(rmon-gen)

add_executable(rmon-decode rmon_decode.c)
target_link_libraries(rmon-decode PRIVATE rattlemon_app)
rattle_warnings(rmon-decode)
