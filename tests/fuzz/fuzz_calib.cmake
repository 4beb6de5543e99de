if(EXISTS ${PROJECT_SOURCE_DIR}/lib/src/calib.c AND EXISTS ${PROJECT_SOURCE_DIR}/lib/include/rattle/monitor.h)
  rattle_add_fuzz(fuzz_calib ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_calib.c)
endif()
