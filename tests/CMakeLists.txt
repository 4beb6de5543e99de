# The test areas, one folder each. Labels: unit, accuracy, fidelity, e2e, target, fuzz, bench
# (bench is never part of a pass/fail run). Every area is always built: a missing dependency
# stops the configure with its name, it never drops a test.
# independent (with accuracy): rattle-analyze on signals from python, tests/independent.
find_package(cmocka CONFIG REQUIRED)
set(RATTLE_CMOCKA ${CMOCKA_LIBRARIES})
include_directories(${CMOCKA_INCLUDE_DIR})
find_package(Python3 COMPONENTS Interpreter REQUIRED)
# Debian's python3 (numpy, matplotlib, scipy, python-can from scripts/deps-apt.txt), not a pyenv shim.
find_program(RATTLE_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

foreach(area fix codec estimator edge node drag physics accuracy error calib coverage sim fidelity independent dbc readout
             analyze e2e badinput purity fuzz bench target-replay docs)
  add_subdirectory(${area})
endforeach()
