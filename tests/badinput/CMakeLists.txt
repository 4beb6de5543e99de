# Bad-input corpus: every case is a data file (cases/*.case: command, expected exit status,
# message patterns, counters), run by one data-driven runner (run_case.py). One ctest per case,
# label unit and badinput; the sanitize preset runs the same cases on the ASan/UBSan build.
file(GLOB BADINPUT_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.case)
foreach(case ${BADINPUT_CASES})
  get_filename_component(name ${case} NAME_WE)
  add_test(NAME badinput.${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py ${case}
                   --src ${PROJECT_SOURCE_DIR}
                   --bin rattlemon=$<TARGET_FILE:rattlemon>
                   --bin rattle-calib=$<TARGET_FILE:rattle-calib>
                   --bin rattle-sim=$<TARGET_FILE:rattle-sim>)
  set_tests_properties(badinput.${name} PROPERTIES LABELS "unit;badinput" TIMEOUT 60)
endforeach()
