# The Cortex-M4 test harness (ctest label `target`) and the target report: runner self-tests,
# bit-exact vectors recorded by the host build of lib, unit checks, the receive ring, the ECU
# application replaying recordings (frames sent = the host build's = rattlemon's), and the
# size / stack / instruction report (`cmake --build --preset cortex-m4 --target report`).
# The board, the ring and the application are the port's (port/cortex-m).
set(CM_DIR ${PROJECT_SOURCE_DIR}/port/cortex-m)
set(TT_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(CM_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${CM_GEN})
# Host C compiler for the build-time generators (vectors, replay tables): they link the HOST build
# of the same lib sources, which is what "bit-exact against the host" compares with.
find_program(RATTLE_HOST_CC NAMES cc gcc clang REQUIRED)
get_target_property(CM_APP_SOURCES rattle_cm_app SOURCES)
get_target_property(CM_APP_EDGE_SOURCES rattle_cm_app_edges SOURCES)

find_program(RATTLE_QEMU_ARM qemu-system-arm REQUIRED)
set(RATTLE_QEMU_CMD ${RATTLE_QEMU_ARM} -M mps2-an386 -nographic -monitor none -serial none
    -semihosting-config enable=on,target=native -kernel)

# rattle_cm_test(<name> <image> [WILL_FAIL]): run an image under QEMU as a ctest.
function(rattle_cm_test name image)
  add_test(NAME ${name} COMMAND ${RATTLE_QEMU_CMD} $<TARGET_FILE:${image}>)
  set_tests_properties(${name} PROPERTIES LABELS target TIMEOUT 300)
  if("WILL_FAIL" IN_LIST ARGN)
    set_tests_properties(${name} PROPERTIES WILL_FAIL TRUE)
  endif()
endfunction()

set(TT_SOURCES target_test.c tt_out_semihost.c)

# --- runner self-tests: a pass, a deliberate failed check, a deliberate fault -----------------
foreach(mode 0 1 2)
  rattle_cm_image(cm_selftest_${mode} SOURCES test_runner_selftest.c ${TT_SOURCES}
    DEFS RATTLE_SELFTEST_FAIL=${mode})
endforeach()
rattle_cm_test(target.runner.pass cm_selftest_0)
rattle_cm_test(target.runner.failed_check_fails cm_selftest_1 WILL_FAIL)
rattle_cm_test(target.runner.fault_fails cm_selftest_2 WILL_FAIL)

# --- host-built generators -----------------------------------------------------------------------
# The lib sources, compiled by the HOST cc into each generator (no dependency on a host build dir).
file(GLOB CM_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/src/*.c)
# the host tools are rebuilt when a lib header changes too (a constant of a public header, e.g.
# RATTLE_EDGE_FIT_BLOCKS, changes the recorded outputs as much as a source does)
file(GLOB_RECURSE CM_LIB_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/src/*.h
  ${PROJECT_SOURCE_DIR}/lib/include/*.h)
set(CM_HOST_CFLAGS -std=c11 -O2 -Wall -Wextra -Wconversion -Wsign-conversion -Werror
    -I${PROJECT_SOURCE_DIR}/lib/include)

# cm_host_tool(<name> INCLUDES <dirs>... SOURCES <files>... LIBS <-l...>): a host executable
# built from the given sources plus the lib sources.
function(cm_host_tool name)
  cmake_parse_arguments(HT "" "" "INCLUDES;SOURCES;LIBS" ${ARGN})
  set(exe ${CM_GEN}/${name})
  list(TRANSFORM HT_INCLUDES PREPEND -I)
  add_custom_command(OUTPUT ${exe}
    COMMAND ${RATTLE_HOST_CC} ${CM_HOST_CFLAGS} ${HT_INCLUDES} ${HT_SOURCES} ${CM_LIB_SOURCES}
      ${HT_LIBS} -o ${exe}
    DEPENDS ${HT_SOURCES} ${CM_LIB_SOURCES} ${CM_LIB_HEADERS}
    COMMENT "Host cc: ${name} (links the host build of lib)" VERBATIM)
  # one target drives the rule: outputs used by several targets must not be built in parallel
  add_custom_target(cm_tool_${name} DEPENDS ${exe})
endfunction()

# cm_generated(<target> <file>): a target that drives the rule producing <file>.
function(cm_generated target file)
  add_custom_target(${target} DEPENDS ${file})
endfunction()

# --- bit-exact fixed-point vectors ---------------------------------------------------------------
set(FV_PER_FN 600 CACHE STRING "random vectors per fixed-point function in the bit-exact test")
cm_host_tool(fix_vectors_gen INCLUDES ${TT_DIR}/vectors
  SOURCES ${TT_DIR}/vectors/fix_vectors_gen.c ${TT_DIR}/vectors/fix_eval.c)
add_custom_command(OUTPUT ${CM_GEN}/fix_vectors.c
  COMMAND ${CM_GEN}/fix_vectors_gen ${FV_PER_FN} ${CM_GEN}/fix_vectors.c
  DEPENDS ${CM_GEN}/fix_vectors_gen
  COMMENT "Recording fixed-point vectors with the host build of lib" VERBATIM)
cm_generated(cm_gen_fix_vectors ${CM_GEN}/fix_vectors.c)
add_dependencies(cm_gen_fix_vectors cm_tool_fix_vectors_gen)
rattle_cm_image(cm_test_fix_bitexact
  SOURCES test_fix_bitexact.c vectors/fix_eval.c ${CM_GEN}/fix_vectors.c ${TT_SOURCES}
  LIBS rattle INCLUDES ${TT_DIR}/vectors)
add_dependencies(cm_test_fix_bitexact cm_gen_fix_vectors)
rattle_cm_test(target.fix.bitexact cm_test_fix_bitexact)

# --- bit-exact stateful vectors: estimator stream, drag, oil ------------------------------------
cm_host_tool(lib_vectors_gen INCLUDES ${TT_DIR}/vectors
  SOURCES ${TT_DIR}/vectors/lib_vectors_gen.c ${TT_DIR}/vectors/lib_eval.c LIBS -lm)
add_custom_command(OUTPUT ${CM_GEN}/lib_vectors.c
  COMMAND ${CM_GEN}/lib_vectors_gen ${CM_GEN}/lib_vectors.c
  DEPENDS ${CM_GEN}/lib_vectors_gen
  COMMENT "Recording estimator/drag/oil vectors with the host build of lib" VERBATIM)
cm_generated(cm_gen_lib_vectors ${CM_GEN}/lib_vectors.c)
add_dependencies(cm_gen_lib_vectors cm_tool_lib_vectors_gen)
rattle_cm_image(cm_test_lib_bitexact
  SOURCES test_lib_bitexact.c vectors/lib_eval.c ${CM_GEN}/lib_vectors.c ${TT_SOURCES}
  LIBS rattle INCLUDES ${TT_DIR}/vectors)
add_dependencies(cm_test_lib_bitexact cm_gen_lib_vectors)
rattle_cm_test(target.lib.bitexact cm_test_lib_bitexact)

# --- unit checks on the target against independent references ---------------------------------
rattle_cm_image(cm_test_unit SOURCES test_unit_target.c ${TT_SOURCES} LIBS rattle)
rattle_cm_test(target.unit cm_test_unit)

rattle_cm_image(cm_test_can_ring SOURCES test_can_ring.c ${TT_SOURCES} LIBS rattle_cm_can)
rattle_cm_test(target.can.ring cm_test_can_ring)


# --- the edge input (issue 14): capture ring, recorded edge stream host = target, bench --------
# edge_gen (host cc, host build of lib) records the stream from tests/edge/edge_wheel.h (driving
# host-sim/wheel.c) and the host lib's run of it; the target image plays it through the capture
# interrupt and the ring;
# edge_compare.sh diffs the two outputs. cm_bench_edge: instructions per edge (report.sh).
set(TE_DIR ${TT_DIR}/edge)
cm_host_tool(edge_gen INCLUDES ${TE_DIR} ${PROJECT_SOURCE_DIR}/tests/edge
  ${PROJECT_SOURCE_DIR}/host-sim
  SOURCES ${TE_DIR}/edge_gen.c ${TE_DIR}/edge_report.c ${PROJECT_SOURCE_DIR}/host-sim/wheel.c
  ${PROJECT_SOURCE_DIR}/host-sim/sensor.c ${PROJECT_SOURCE_DIR}/host-sim/textout.c
  ${PROJECT_SOURCE_DIR}/host-sim/numfmt.c LIBS -lm)
add_custom_command(OUTPUT ${CM_GEN}/edge_stream.c ${CM_GEN}/edge_expected.txt
  COMMAND ${CM_GEN}/edge_gen ${CM_GEN}/edge_stream.c ${CM_GEN}/edge_expected.txt
  DEPENDS ${CM_GEN}/edge_gen
  COMMENT "Recording the edge stream and the host build of lib's run of it" VERBATIM)
cm_generated(cm_gen_edge_stream ${CM_GEN}/edge_stream.c)
add_dependencies(cm_gen_edge_stream cm_tool_edge_gen)
rattle_cm_image(cm_test_edge_ring SOURCES test_edge_ring.c ${TT_SOURCES} LIBS rattle_cm_edge)
rattle_cm_test(target.edge.ring cm_test_edge_ring)
rattle_cm_image(cm_edge_replay SOURCES ${TE_DIR}/edge_main.c ${TE_DIR}/edge_report.c
  ${CM_GEN}/edge_stream.c LIBS rattle_cm_edge INCLUDES ${TE_DIR})
add_dependencies(cm_edge_replay cm_gen_edge_stream)
add_test(NAME target.edge.bitexact COMMAND ${TE_DIR}/edge_compare.sh ${CM_GEN}/edge_expected.txt
  ${RATTLE_QEMU_CMD} $<TARGET_FILE:cm_edge_replay>)
set_tests_properties(target.edge.bitexact PROPERTIES LABELS target TIMEOUT 300)
rattle_cm_image(cm_bench_edge SOURCES ${TE_DIR}/edge_bench.c bench_mark.c ${CM_GEN}/edge_stream.c
  LIBS rattle_cm_edge INCLUDES ${TE_DIR})
add_dependencies(cm_bench_edge cm_gen_edge_stream)

# --- analysis build of lib: same sources and flags as `rattle`, plus the call graph ------------
add_library(cm_lib_callgraph OBJECT ${CM_LIB_SOURCES})
target_include_directories(cm_lib_callgraph PRIVATE ${PROJECT_SOURCE_DIR}/lib/include)
target_compile_options(cm_lib_callgraph PRIVATE -ffreestanding -fno-builtin -fstack-usage
  -fcallgraph-info=su)
target_compile_definitions(cm_lib_callgraph PRIVATE RATTLE_NO_KINEMATIC=1) # as the ECU links it
rattle_warnings(cm_lib_callgraph)

rattle_cm_image(cm_lib_whole SOURCES lib_whole_main.c)
target_link_options(cm_lib_whole PRIVATE -Wl,--no-gc-sections)
target_link_libraries(cm_lib_whole PRIVATE -Wl,--whole-archive rattle_ecu -Wl,--no-whole-archive)

# --- checks that fail the build's tests: purity of lib ------------------------------------------
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME target.lib.purity COMMAND ${Python3_EXECUTABLE} ${TT_DIR}/tools/lib_report.py
  --lib $<TARGET_FILE:rattle> --tool-prefix arm-none-eabi-)
set_tests_properties(target.lib.purity PROPERTIES LABELS target)
# the project's purity script on the ARM archive
add_test(NAME target.lib.purity_script
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-purity.sh --no-src $<TARGET_FILE:rattle>)
set_tests_properties(target.lib.purity_script PROPERTIES LABELS target)
# the call graph must be bounded: no recursion, no dynamic frame, no indirect call
add_test(NAME target.lib.stack_bounded COMMAND sh -c "${Python3_EXECUTABLE} ${TT_DIR}/tools/stack_depth.py --image $<TARGET_FILE:cm_lib_whole> --objdump arm-none-eabi-objdump $(find ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/cm_lib_callgraph.dir -name '*.ci')")
set_tests_properties(target.lib.stack_bounded PROPERTIES LABELS target)

# --- `report`: everything of report.sh ---------------------------------------------------------
add_custom_target(report COMMAND ${TT_DIR}/report.sh ${CMAKE_BINARY_DIR} USES_TERMINAL VERBATIM)
add_dependencies(report rattle rattle_ecu cm_lib_callgraph cm_lib_whole)

# --- the ECU application replaying recordings: frames sent = the host build's -------------------
# app/ is target-independent: the host generator compiles the very same files.
file(GLOB CM_CONF_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/conf/*.c)
# host library for the INI loader, asked of the host cc (find_library searches the target here)
execute_process(COMMAND ${RATTLE_HOST_CC} -print-file-name=libinih.so OUTPUT_VARIABLE CM_INIH
  OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT IS_ABSOLUTE "${CM_INIH}")
  message(FATAL_ERROR "tests/target: the host cc finds no libinih.so (install libinih-dev)")
endif()
cm_host_tool(replay_gen
  INCLUDES ${CM_DIR} ${CM_DIR}/app ${TT_DIR}/replay ${PROJECT_SOURCE_DIR}/conf/include
  SOURCES ${TT_DIR}/replay/replay_gen.c ${TT_DIR}/replay/calib_ini.c ${CM_APP_SOURCES}
    ${CM_CONF_SOURCES} LIBS -linih -lm)
cm_host_tool(log_gen SOURCES ${TT_DIR}/replay/log_gen.c LIBS -lm)
add_custom_command(OUTPUT ${CM_GEN}/faults.log
  COMMAND ${CM_GEN}/log_gen ${CM_GEN}/faults.log 8
  DEPENDS ${CM_GEN}/log_gen COMMENT "Writing the bus-fault log with the host codec" VERBATIM)
cm_generated(cm_gen_faults_log ${CM_GEN}/faults.log)
add_dependencies(cm_gen_faults_log cm_tool_log_gen)


# cm_replay(<name> <log> [<gearbox.ini>]): tables from the log + the ECU image that replays
# and checks them (gearbox default: examples/table1.ini).
function(cm_replay name log)
  set(ini ${PROJECT_SOURCE_DIR}/examples/table1.ini)
  if(ARGC GREATER 2)
    set(ini ${ARGV2})
  endif()
  set(tab ${CM_GEN}/replay_${name}.c)
  add_custom_command(OUTPUT ${tab}
    COMMAND ${CM_GEN}/replay_gen ${ini} ${log} ${tab}
    DEPENDS ${CM_GEN}/replay_gen ${log} ${ini}
    COMMENT "Replay tables for ${name}: host build of the ECU application" VERBATIM)
  cm_generated(cm_gen_replay_${name} ${tab})
  add_dependencies(cm_gen_replay_${name} cm_tool_replay_gen cm_gen_faults_log)
  rattle_cm_image(cm_ecu_${name}
    SOURCES ecu_main.c replay_hal.c ${tab}
    LIBS rattle_cm_app INCLUDES ${TT_DIR}/replay)
  rattle_cm_test(target.replay.${name} cm_ecu_${name})
  # the same image printing every status frame as a candump -L line (for docs and diffing)
  rattle_cm_image(cm_ecu_${name}_print
    SOURCES ecu_main.c replay_hal.c ${tab}
    LIBS rattle_cm_app INCLUDES ${TT_DIR}/replay DEFS RATTLE_ECU_PRINT=1)
  add_dependencies(cm_ecu_${name} cm_gen_replay_${name})
  add_dependencies(cm_ecu_${name}_print cm_gen_replay_${name})
endfunction()
cm_replay(sim ${TT_DIR}/replay/idle_table1.log)
rattle_cm_image(cm_test_calib SOURCES test_calib_target.c ${CM_GEN}/replay_sim.c
  ${TT_SOURCES} LIBS rattle_cm_app INCLUDES ${TT_DIR}/replay)
add_dependencies(cm_test_calib cm_gen_replay_sim)
rattle_cm_test(target.calib cm_test_calib)
cm_replay(faults ${CM_GEN}/faults.log)
cm_replay(five ${TT_DIR}/replay/idle_five_speed.log ${PROJECT_SOURCE_DIR}/examples/five-speed.ini)
# the contract's rules (a non-rattling pair, a stale input, a saturated value) on the target
cm_replay(contract ${CM_GEN}/faults.log ${TT_DIR}/replay/contract.ini)
# the edge-fed ECU (port/cortex-m/app/ecu_edges.c): the recorded edge stream through the capture
# interrupt, the ring and rattle_node_on_edges, with the Table 1 calibration of the sim replay;
# every frame sent = the host build's (edge_node_gen, the same application and player code)
cm_host_tool(edge_node_gen
  INCLUDES ${TE_DIR} ${CM_DIR} ${CM_DIR}/app ${TT_DIR}/replay
  SOURCES ${TE_DIR}/edge_node_gen.c ${TE_DIR}/edge_node_play.c ${CM_GEN}/edge_stream.c
    ${CM_GEN}/replay_sim.c ${CM_APP_SOURCES} ${CM_APP_EDGE_SOURCES} ${CM_DIR}/edge_ring.c
    ${CM_DIR}/can_ring.c LIBS -lm)
add_dependencies(cm_tool_edge_node_gen cm_gen_edge_stream cm_gen_replay_sim)
add_custom_command(OUTPUT ${CM_GEN}/edge_node_expected.txt
  COMMAND ${CM_GEN}/edge_node_gen ${CM_GEN}/edge_node_expected.txt
  DEPENDS ${CM_GEN}/edge_node_gen
  COMMENT "The edge-fed ECU application's frames, host build" VERBATIM)
cm_generated(cm_gen_edge_node ${CM_GEN}/edge_node_expected.txt)
add_dependencies(cm_gen_edge_node cm_tool_edge_node_gen)
rattle_cm_image(cm_ecu_edges SOURCES ${TE_DIR}/edge_node_main.c ${TE_DIR}/edge_node_play.c
  ${CM_GEN}/edge_stream.c ${CM_GEN}/replay_sim.c LIBS rattle_cm_app_edges
  INCLUDES ${TE_DIR} ${TT_DIR}/replay)
add_dependencies(cm_ecu_edges cm_gen_edge_stream cm_gen_replay_sim cm_gen_edge_node)
add_test(NAME target.edge.node COMMAND ${TE_DIR}/edge_compare.sh --prefix=node
  ${CM_GEN}/edge_node_expected.txt ${RATTLE_QEMU_CMD} $<TARGET_FILE:cm_ecu_edges>)
set_tests_properties(target.edge.node PROPERTIES LABELS target TIMEOUT 300)
# the ECU image of record (sizes in the report): the rattle-sim replay
add_custom_target(cm_ecu ALL COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:cm_ecu_sim>
  ${CMAKE_CURRENT_BINARY_DIR}/cm_ecu.elf DEPENDS cm_ecu_sim VERBATIM)

# --- benchmark image (instruction counts, state sizes, measured stack); run by `report` -------
rattle_cm_image(cm_bench SOURCES bench/bench_main.c bench/bench_signal.c bench_mark.c
  LIBS rattle_ecu INCLUDES ${TT_DIR}/bench)
if(TARGET rattle_cm_app)
  target_link_libraries(cm_bench PRIVATE rattle_cm_app)
  target_compile_definitions(cm_bench PRIVATE RATTLE_CM_HAVE_MONITOR=1)
endif()

# --- the same benchmark with lib at -O2 (the preset builds MinSizeRel, -Os): speed vs size -----
add_library(cm_lib_o2 STATIC ${CM_LIB_SOURCES})
target_include_directories(cm_lib_o2 PUBLIC ${PROJECT_SOURCE_DIR}/lib/include)
target_compile_options(cm_lib_o2 PRIVATE -ffreestanding -fno-builtin -O2)
target_compile_definitions(cm_lib_o2 PUBLIC RATTLE_NO_KINEMATIC=1)
rattle_warnings(cm_lib_o2)
add_library(cm_app_o2 STATIC ${CM_APP_SOURCES} ${CM_DIR}/can_ring.c)
target_include_directories(cm_app_o2 PUBLIC ${CM_DIR} ${CM_DIR}/app)
target_compile_options(cm_app_o2 PRIVATE -O2)
target_link_libraries(cm_app_o2 PUBLIC cm_lib_o2)
rattle_warnings(cm_app_o2)
rattle_cm_image(cm_bench_o2 SOURCES bench/bench_main.c bench/bench_signal.c bench_mark.c
  LIBS cm_app_o2 INCLUDES ${TT_DIR}/bench)

# `report` reads every image: build them first (those that exist in this configuration)
add_dependencies(report cm_bench cm_bench_o2 cm_ecu cm_bench_edge cm_edge_replay)
