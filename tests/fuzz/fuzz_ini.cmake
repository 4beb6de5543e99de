if(TARGET rattle_conf AND EXISTS ${PROJECT_SOURCE_DIR}/lib/include/rattle/gear.h)
  rattle_add_fuzz(fuzz_ini ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_ini.c)
  target_link_libraries(fuzz_ini PRIVATE rattle_conf)
endif()
