# rattle: on-vehicle gear rattle severity from pinion speed (fixed-point core + host tools).
# Dependency direction: lib <- (port, host-sim, tools, tests). Nothing depends on port or host-sim.
cmake_minimum_required(VERSION 3.20)
project(rattle VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Built as a subproject (add_subdirectory from an ECU or host project), rattle builds lib only
# by default: the host tools, tests and benchmarks are for this repository's own builds.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(RATTLE_TOP_LEVEL ON)
else()
  set(RATTLE_TOP_LEVEL OFF)
endif()
option(RATTLE_HOST "Build host-only parts (reference, tools, simulator, daemon, tests)"
       ${RATTLE_TOP_LEVEL})
option(RATTLE_TESTS "Build the test suite (host; with the cross toolchain: the QEMU target tests)"
       ${RATTLE_TOP_LEVEL})
option(RATTLE_BENCH "Build benchmarks" ${RATTLE_TOP_LEVEL})
option(RATTLE_COVERAGE "Instrument for coverage (gcov)" OFF)
option(RATTLE_SANITIZE "Build with ASan + UBSan, no recovery" OFF)
option(RATTLE_FUZZ "Build libFuzzer targets (clang only)" OFF)

include(cmake/warnings.cmake)

if(RATTLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(RATTLE_FUZZ)
  # Coverage feedback and sanitizers for every object; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RATTLE_COVERAGE)
  add_compile_options(--coverage -O0)
  add_link_options(--coverage)
endif()

add_subdirectory(lib)

if(RATTLE_HOST)
  enable_testing()
  foreach(part ref conf tools host-sim port/posix)
    add_subdirectory(${part})
  endforeach()
  if(RATTLE_TESTS)
    add_subdirectory(tests)
  endif()
endif()

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  # the Cortex-M4 port's libraries (CAN ring rattle_cm_can, ECU application rattle_cm_app, edge
  # ring rattle_cm_edge, rattle_cm_app_edges; as a subproject built only when linked); then the
  # QEMU tests, the reference images and the target report
  if(RATTLE_TOP_LEVEL)
    add_subdirectory(port/cortex-m)
  else()
    add_subdirectory(port/cortex-m EXCLUDE_FROM_ALL)
  endif()
  if(RATTLE_TESTS)
    enable_testing()
    add_subdirectory(tests/target)
  endif()
endif()
