# rattle-calib: design report and const calibration emitter (double precision, host only).
add_executable(rattle-calib main.c calib_model.c calib_report.c calib_emit.c)
target_link_libraries(rattle-calib PRIVATE rattle_conf rattle_ref rattle m)
rattle_warnings(rattle-calib)
install(TARGETS rattle-calib RUNTIME DESTINATION bin)
