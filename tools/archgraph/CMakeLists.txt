# The dependency picture of docs/architecture.md, generated from the #include lines: the test
# fails when the committed graph differs from the sources, or when a dependency points the
# forbidden way (lib uses nothing; only tests depend on a port or the simulator).
add_test(NAME architecture_graph
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/archgraph.py
                 --root ${PROJECT_SOURCE_DIR} --check ${PROJECT_SOURCE_DIR}/docs/img/architecture.dot)
set_tests_properties(architecture_graph PROPERTIES LABELS unit)
