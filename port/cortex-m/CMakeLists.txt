# Bare-metal Cortex-M4 port for QEMU mps2-an386: the board support (startup, vector table,
# semihosting, linker script), the CAN receive ring and the ECU application glue around lib's bus
# node. The on-target tests, the replay images and the reports are the test harness's
# (tests/target). Only added when cross-compiling (CMAKE_SYSTEM_NAME Generic, preset cortex-m4).
set(CM_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# --- board support: startup, vector table, semihosting ----------------------------------------
add_library(rattle_cm_board STATIC target/startup.c target/semihost.c)
target_include_directories(rattle_cm_board PUBLIC ${CM_DIR}/target)
target_compile_options(rattle_cm_board PRIVATE -ffreestanding)
rattle_warnings(rattle_cm_board)

# rattle_cm_image(<name> SOURCES ... [LIBS ...] [DEFS ...]): one QEMU-runnable ELF with a map file.
function(rattle_cm_image name)
  cmake_parse_arguments(IMG "" "" "SOURCES;LIBS;DEFS;INCLUDES" ${ARGN})
  add_executable(${name} ${IMG_SOURCES})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_libraries(${name} PRIVATE ${IMG_LIBS} rattle_cm_board)
  target_include_directories(${name} PRIVATE ${CM_DIR} ${CM_DIR}/app ${CMAKE_CURRENT_SOURCE_DIR} ${IMG_INCLUDES})
  target_compile_definitions(${name} PRIVATE ${IMG_DEFS})
  target_link_options(${name} PRIVATE -T${CM_DIR}/target/mps2-an386.ld -nostartfiles
    -Wl,--gc-sections -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map -Wl,--print-memory-usage)
  set_target_properties(${name} PROPERTIES LINK_DEPENDS ${CM_DIR}/target/mps2-an386.ld)
  rattle_warnings(${name})
endfunction()

# --- lib as the ECU links it: without the kinematic impact model (RATTLE_NO_KINEMATIC: its
# solver is the deepest stack and 4.9 KB of flash; selecting it gives RATTLE_ERR_NOT_BUILT at
# calibration, docs/porting.md). The on-target bit-exact tests keep the whole lib (rattle).
file(GLOB CM_ECU_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/src/*.c)
add_library(rattle_ecu STATIC ${CM_ECU_LIB_SOURCES})
target_include_directories(rattle_ecu PUBLIC ${PROJECT_SOURCE_DIR}/lib/include)
target_compile_definitions(rattle_ecu PUBLIC RATTLE_NO_KINEMATIC=1)
target_compile_options(rattle_ecu PRIVATE -ffreestanding -fno-builtin -fstack-usage)
rattle_warnings(rattle_ecu)
# --- CAN HAL: the lock-free receive ring ---------------------------------------------------------
add_library(rattle_cm_can STATIC can_ring.c)
target_include_directories(rattle_cm_can PUBLIC ${CM_DIR})
target_link_libraries(rattle_cm_can PUBLIC rattle_ecu)
rattle_warnings(rattle_cm_can)
# --- input-capture HAL: the lock-free ring of tooth-edge timer counts, fed into lib's edge input
add_library(rattle_cm_edge STATIC edge_ring.c)
target_include_directories(rattle_cm_edge PUBLIC ${CM_DIR})
target_link_libraries(rattle_cm_edge PUBLIC rattle_ecu)
rattle_warnings(rattle_cm_edge)
# --- the ECU application: calibration check, then lib's bus node ---------------------------------
set(CM_APP_SOURCES ${CM_DIR}/app/ecu_app.c)
add_library(rattle_cm_app STATIC ${CM_APP_SOURCES})
target_include_directories(rattle_cm_app PUBLIC ${CM_DIR}/app)
target_link_libraries(rattle_cm_app PUBLIC rattle_ecu rattle_cm_can)
rattle_warnings(rattle_cm_app)
# --- the ECU application fed from a toothed wheel: the node's speed from the edge input -------
set(CM_APP_EDGE_SOURCES ${CM_DIR}/app/ecu_edges.c)
add_library(rattle_cm_app_edges STATIC ${CM_APP_EDGE_SOURCES})
target_include_directories(rattle_cm_app_edges PUBLIC ${CM_DIR}/app)
target_link_libraries(rattle_cm_app_edges PUBLIC rattle_cm_app rattle_cm_edge)
rattle_warnings(rattle_cm_app_edges)
