# Double-precision reference: host only, never part of an ECU build. Same algorithms as lib/.
file(GLOB RATTLE_REF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
if(RATTLE_REF_SOURCES)
  add_library(rattle_ref STATIC ${RATTLE_REF_SOURCES})
  add_library(rattle::ref ALIAS rattle_ref)
  target_include_directories(rattle_ref PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(rattle_ref PUBLIC rattle m)
  rattle_warnings(rattle_ref)
endif()
