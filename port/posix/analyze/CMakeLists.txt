# rattle-analyze: rattlemon's application logic (rattlemon_app) over recorded data.
find_program(RATTLE_ANALYZE_PY NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RATTLE_ANALYZE_PY)
  find_program(RATTLE_ANALYZE_PY NAMES python3)
endif()
if(NOT RATTLE_ANALYZE_PY)
  set(RATTLE_ANALYZE_PY /usr/bin/python3) # run time says so when it is missing (exit status 4)
endif()

add_executable(rattle-analyze rattle_analyze.c ran_csv.c ran_edges.c ran_source.c ran_text.c
  ran_updates.c)
target_link_libraries(rattle-analyze PRIVATE rattlemon_app m)
target_compile_definitions(rattle-analyze PRIVATE _GNU_SOURCE)
target_compile_definitions(rattle-analyze PRIVATE
  RATTLE_ANALYZE_PYTHON="${RATTLE_ANALYZE_PY}"
  RATTLE_ANALYZE_PLOT="${CMAKE_CURRENT_SOURCE_DIR}/plot_analysis.py")
rattle_warnings(rattle-analyze)

install(TARGETS rattle-analyze RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES rattle-analyze.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
