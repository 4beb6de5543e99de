# rattle_canlog: host-only parse/format of can-utils text (candump -L lines, "123#DEADBEEF").
add_library(rattle_canlog STATIC canlog.c)
target_include_directories(rattle_canlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rattle_canlog PUBLIC rattle)
rattle_warnings(rattle_canlog)
