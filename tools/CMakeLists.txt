# Host tools, one folder each.
foreach(tool gen rattle-calib target-replay)
  add_subdirectory(${tool})
endforeach()
