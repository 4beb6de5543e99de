# rattle-sim: the plant simulator (double precision, host only). Uses lib (codec, monitor),
# ref/ (drag reference) and conf/ (gearbox INI); nothing depends on host-sim.
find_library(RATTLE_SIM_INIH inih REQUIRED)
find_program(RATTLE_SIM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RATTLE_SIM_PYTHON)
  find_program(RATTLE_SIM_PYTHON NAMES python3)
endif()

set(RATTLE_SIM_CORE
  lin2.c drive.c pair.c truth.c predict.c driveline.c sensor.c wheel.c scenario.c bus_out.c numfmt.c textout.c
  plant_setup.c sim_drv.c lib_models.c run.c sweep.c validate.c bench.c fidelity.c)
add_library(rattle_sim_core STATIC ${RATTLE_SIM_CORE})
target_include_directories(rattle_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rattle_sim_core PUBLIC rattle rattle_ref rattle_conf ${RATTLE_SIM_INIH} m)
target_compile_definitions(rattle_sim_core PUBLIC _GNU_SOURCE
  RATTLE_SIM_PYTHON="${RATTLE_SIM_PYTHON}"
  RATTLE_SIM_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_fig9.py"
  RATTLE_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
rattle_warnings(rattle_sim_core)
# The simulator is a numerical tool: always optimised (bench and sweeps), except for coverage.
# -fno-math-errno: sqrt is the instruction alone (the simulator never reads errno after a math
# call; the results are the same, sqrt being correctly rounded either way).
if(NOT RATTLE_COVERAGE)
  target_compile_options(rattle_sim_core PRIVATE -O3 -fno-math-errno)
endif()
# The exact acceleration integral multiplies and divides complex numbers that are never infinite
# or NaN: skip the C99 Annex G special-case library calls there.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(lin2.c PROPERTIES COMPILE_OPTIONS -fcx-limited-range)
endif()

add_executable(rattle-sim main.c)
target_link_libraries(rattle-sim PRIVATE rattle_sim_core)
# --version prints the project's version (rattlemon and rattle-analyze print the same number)
target_compile_definitions(rattle-sim PRIVATE RATTLE_SIM_VERSION="${PROJECT_VERSION}")
# Link-time optimisation across the simulator's files (the integrator's calls into lin2.c, drive.c
# and the output formats inline): about 2.5 % fewer instructions per run, the same bits (it does
# not change the floating-point semantics). Not with coverage (the counters are per file).
include(CheckIPOSupported)
check_ipo_supported(RESULT RATTLE_SIM_IPO LANGUAGES C)
if(RATTLE_SIM_IPO AND NOT RATTLE_COVERAGE)
  set_property(TARGET rattle_sim_core rattle-sim PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
endif()
rattle_warnings(rattle-sim)
