# rattle-calib: design report (double, ref/) and const calibration emitter (the image of
# rattle_calib_build, lib); host only.
add_executable(rattle-calib main.c calib_eval.c calib_report.c)
target_link_libraries(rattle-calib PRIVATE rattle_conf rattle_ref rattle m)
# --version prints the project's version (rattlemon and rattle-analyze print the same number)
target_compile_definitions(rattle-calib PRIVATE RATTLE_CALIB_TOOL_VERSION="${PROJECT_VERSION}")
rattle_warnings(rattle-calib)
install(TARGETS rattle-calib RUNTIME DESTINATION bin)
