if(TARGET rattlemon_app)
  rattle_add_fuzz(fuzz_rattlemon ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_rattlemon.c)
  target_link_libraries(fuzz_rattlemon PRIVATE rattlemon_app)
  target_compile_definitions(fuzz_rattlemon PRIVATE
    RATTLE_FUZZ_DEFAULT_GEARBOX="${PROJECT_SOURCE_DIR}/examples/table1.ini")
endif()
