# rattle-analyze (port/posix/analyze, docs/analyze.md): bad input, figures against known values
# and the simulator's truth, the python-can route for ASC/BLF logs. Label unit; about 2 s each.
# The python-can route needs Debian's python3 (python3-can, scripts/deps-apt.txt); the test fails,
# and says so, when that python has no python-can.
set(RAN_ARGS $<TARGET_FILE:rattle-analyze> $<TARGET_FILE:rattle-sim> ${PROJECT_SOURCE_DIR})
foreach(t bad_input figures python_can edges plot_legend)
  set(extra)
  if(t STREQUAL "python_can" OR t STREQUAL "plot_legend")
    set(extra ${RATTLE_SYSTEM_PYTHON})
  elseif(t STREQUAL "figures")
    set(extra $<TARGET_FILE:rattlemon>)
  endif()
  add_test(NAME analyze_${t}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.sh ${RAN_ARGS}
                   ${CMAKE_CURRENT_BINARY_DIR}/${t} ${extra})
  set_tests_properties(analyze_${t} PROPERTIES LABELS unit TIMEOUT 120
                       FAIL_REGULAR_EXPRESSION "^FAIL ")
endforeach()
