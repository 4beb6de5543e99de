# Host half of the on-target replay test (tests/target): the ECU application compiled for the
# host must send exactly the frames the host daemon sends for the same recording:
#   rattle-target-replay INI LOG tables.c --write ecu.log   ==   rattlemon -r LOG -c INI -w d.log
# The cortex-m4 preset then checks that the Cortex-M4 image sends exactly the host build's frames
# (target.replay.*), so image == host build == daemon.
set(CM ${PROJECT_SOURCE_DIR}/port/cortex-m)
set(TT ${PROJECT_SOURCE_DIR}/tests/target)
set(src ${CMAKE_CURRENT_SOURCE_DIR})
set(dir ${CMAKE_CURRENT_BINARY_DIR})

add_executable(rattle-target-replay ${TT}/replay/replay_gen.c ${TT}/replay/calib_ini.c
  ${CM}/app/ecu_app.c)
target_include_directories(rattle-target-replay PRIVATE ${CM} ${CM}/app ${TT}/replay)
target_link_libraries(rattle-target-replay PRIVATE rattle rattle_conf)
rattle_warnings(rattle-target-replay)

add_executable(rattle-target-faultlog ${TT}/replay/log_gen.c)
target_link_libraries(rattle-target-faultlog PRIVATE rattle m)
rattle_warnings(rattle-target-faultlog)

foreach(case sim faults five contract)
  set(ini ${PROJECT_SOURCE_DIR}/examples/table1.ini)
  set(pre "")
  if(case STREQUAL "contract")
    # the contract's rules on both ports: a non-rattling pair, a stale input, a saturated value
    set(log ${dir}/contract.log)
    set(ini ${TT}/replay/contract.ini)
    set(pre "$<TARGET_FILE:rattle-target-faultlog> ${log} 8 && ")
  elseif(case STREQUAL "sim")
    set(log ${TT}/replay/idle_table1.log)
  elseif(case STREQUAL "five")
    set(log ${TT}/replay/idle_five_speed.log)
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
  COMMAND sh -c "$<TARGET_FILE:rattle-target-faultlog> ${dir}/contract_cases.log 8 && $<TARGET_FILE:rattlemon> -r ${dir}/contract_cases.log -c ${TT}/replay/contract.ini --json -q > ${dir}/contract.jsonl && ${src}/contract_check.py ${dir}/contract.jsonl")
set_tests_properties(target_replay.contract_cases PROPERTIES LABELS e2e)
