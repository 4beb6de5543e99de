# Host tools, one folder each.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
foreach(tool archgraph gen rattle-calib study)
  add_subdirectory(${tool})
endforeach()
