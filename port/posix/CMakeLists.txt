# rattlemon: the SocketCAN daemon (Linux only). Dependencies point inward: lib, lib/conf.
# rattlemon_app (frame handling, no I/O) is a library of its own so tests and fuzz targets can
# drive it with frames.
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  return()
endif()
if(NOT TARGET rattle_conf OR NOT TARGET rattle_canlog)
  message(STATUS "port/posix: rattle_conf (lib/conf) or rattle_canlog (tools/canlog) not available, rattlemon not built")
  return()
endif()

# The monitor (lib/src/monitor*.c) is another part's work in progress: build once it exists.
file(GLOB RMON_MONITOR_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/src/monitor*.c)
if(NOT RMON_MONITOR_SRC AND NOT RATTLEMON_ALLOW_STUB)
  message(STATUS "port/posix: lib monitor not implemented yet, rattlemon not built")
  return()
endif()

add_library(rattlemon_app STATIC rmon_app.c rmon_feed.c rmon_out.c rmon_replay.c)
target_include_directories(rattlemon_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rattlemon_app PUBLIC rattle rattle_conf rattle_canlog PRIVATE m)
target_compile_definitions(rattlemon_app PRIVATE _GNU_SOURCE)
rattle_warnings(rattlemon_app)

add_executable(rattlemon rattlemon.c can_socket.c rmon_log.c)
target_link_libraries(rattlemon PRIVATE rattlemon_app)
rattle_warnings(rattlemon)

include(GNUInstallDirs)
install(TARGETS rattlemon RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES rattlemon.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# rattle-analyze: the same monitor over recorded data (CSV or candump -L log), docs/analyze.md.
add_subdirectory(analyze)
