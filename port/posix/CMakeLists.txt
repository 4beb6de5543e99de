# rattlemon: the SocketCAN daemon (Linux only). Dependencies point inward: lib, conf/.
# rattlemon_app (frame handling, no I/O) is a library of its own so tests and fuzz targets can
# drive it with frames.
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  message(FATAL_ERROR "port/posix (rattlemon, SocketCAN) builds on Linux only: RATTLE_HOST=OFF elsewhere")
endif()

add_library(rattlemon_app STATIC rmon_app.c rmon_feed.c rmon_out.c rmon_replay.c canlog.c)
target_include_directories(rattlemon_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rattlemon_app PUBLIC rattle rattle_conf PRIVATE m)
target_compile_definitions(rattlemon_app PRIVATE _GNU_SOURCE)
rattle_warnings(rattlemon_app)

add_executable(rattlemon rattlemon.c rmon_opts.c can_socket.c rmon_log.c)
target_link_libraries(rattlemon PRIVATE rattlemon_app)
rattle_warnings(rattlemon)

include(GNUInstallDirs)
install(TARGETS rattlemon RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES rattlemon.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# rattle-analyze: the same monitor over recorded data (CSV or candump -L log), docs/analyze.md.
add_subdirectory(analyze)
