# Host tools, one folder each.
foreach(tool canlog gen rattle-calib target-replay)
  add_subdirectory(${tool})
endforeach()
