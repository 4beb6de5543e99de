# Every sub-folder with a CMakeLists.txt is a test area owned by one part of the project.
# Labels: unit, accuracy, e2e, target, fuzz, bench (bench is never part of a pass/fail run).
find_package(cmocka CONFIG QUIET)
file(GLOB RATTLE_TEST_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${RATTLE_TEST_AREAS})
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
