# Studies behind docs/physics.md's limits (not tests: minutes each). grid_study: candidate rebound
# table grids against a fidelity CSV; harmonics.py: the severity with a harmonic in the drive.
add_executable(grid_study grid_study.c)
target_link_libraries(grid_study PRIVATE rattle_ref m)
rattle_warnings(grid_study)
target_compile_options(grid_study PRIVATE -O2)
