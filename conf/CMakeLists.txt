# Host-only loader of the gearbox description INI (inih). Never part of an ECU build.
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
add_library(rattle_conf STATIC gearbox_load.c gearbox_keys.c gearbox_convert.c calib_emit.c speed_check.c)
add_library(rattle::conf ALIAS rattle_conf)
target_include_directories(rattle_conf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rattle_conf PUBLIC rattle PRIVATE PkgConfig::INIH m)
rattle_warnings(rattle_conf)
