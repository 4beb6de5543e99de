# Host half of the on-target replay test (port/cortex-m): the ECU application compiled for the
# host must send exactly the frames the host daemon sends for the same recording:
#   rattle-target-replay INI LOG tables.c --write ecu.log   ==   rattlemon -r LOG -c INI -w d.log
# The cortex-m4 preset then checks that the Cortex-M4 image sends exactly the host build's frames
# (target.replay.*), so image == host build == daemon.
set(CM ${PROJECT_SOURCE_DIR}/port/cortex-m)

add_executable(rattle-target-replay ${CM}/replay/replay_gen.c ${CM}/replay/calib_emit.c
  ${CM}/app/ecu_app.c)
target_include_directories(rattle-target-replay PRIVATE ${CM} ${CM}/app ${CM}/replay)
target_link_libraries(rattle-target-replay PRIVATE rattle rattle_conf)
rattle_warnings(rattle-target-replay)

add_executable(rattle-target-faultlog ${CM}/replay/log_gen.c)
target_link_libraries(rattle-target-faultlog PRIVATE rattle m)
rattle_warnings(rattle-target-faultlog)

# rattlemon is defined later (port/posix comes after tools/): register the tests at the end.
# The deferred call runs in the top-level directory's scope: pass this folder's paths along.
set_property(GLOBAL PROPERTY TARGET_REPLAY_DIRS ${CM} ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR})
function(target_replay_tests)
  get_property(dirs GLOBAL PROPERTY TARGET_REPLAY_DIRS)
  list(GET dirs 0 CM)
  list(GET dirs 1 src)
  list(GET dirs 2 dir)
  foreach(case sim faults five contract)
    set(ini ${PROJECT_SOURCE_DIR}/examples/table1.ini)
    set(pre "")
    if(case STREQUAL "contract")
      # the contract's rules on both ports: a non-rattling pair, a stale input, a saturated value
      set(log ${dir}/contract.log)
      set(ini ${CM}/replay/contract.ini)
      set(pre "$<TARGET_FILE:rattle-target-faultlog> ${log} 8 && ")
    elseif(case STREQUAL "sim")
      set(log ${CM}/replay/idle_table1.log)
    elseif(case STREQUAL "five")
      set(log ${CM}/replay/idle_five_speed.log)
      set(ini ${PROJECT_SOURCE_DIR}/examples/five-speed.ini)
    else()
      set(log ${dir}/faults.log)
      set(pre "$<TARGET_FILE:rattle-target-faultlog> ${log} 8 && ")
    endif()
    add_test(NAME target_replay.daemon_equal.${case}
      COMMAND sh -c "${pre}${src}/compare.sh $<TARGET_FILE:rattlemon> $<TARGET_FILE:rattle-target-replay> ${ini} ${log} ${dir}/${case}")
    set_tests_properties(target_replay.daemon_equal.${case} PROPERTIES LABELS e2e)
  endforeach()
  add_test(NAME target_replay.contract_cases
    COMMAND sh -c "$<TARGET_FILE:rattle-target-faultlog> ${dir}/contract_cases.log 8 && $<TARGET_FILE:rattlemon> -r ${dir}/contract_cases.log -c ${CM}/replay/contract.ini --json -q > ${dir}/contract.jsonl && ${src}/contract_check.py ${dir}/contract.jsonl")
  set_tests_properties(target_replay.contract_cases PROPERTIES LABELS e2e)
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL target_replay_tests)
