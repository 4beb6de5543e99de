# Generated text kept in the docs (tables from the DBC, a program's --help): each page's
# `<!-- generated: COMMAND -->` sections must equal what COMMAND prints now
# (tools/docgen/docsections.py; `--write PAGE` rewrites them).
foreach(page bus daemon)
  add_test(NAME docs_${page}_generated
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/docgen/docsections.py --check
                   ${PROJECT_SOURCE_DIR}/docs/${page}.md --path $<TARGET_FILE_DIR:rattlemon>)
  set_tests_properties(docs_${page}_generated PROPERTIES LABELS unit)
endforeach()

# The C examples of the guides compile against the real headers with -Werror (every result
# checked, signatures current): tests/docs/snippets.py, the integrator's own functions in
# tests/docs/snippet_prelude.h.
foreach(page porting estimator physics)
  add_test(NAME docs_${page}_examples
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/snippets.py
                   ${PROJECT_SOURCE_DIR}/docs/${page}.md --cc ${CMAKE_C_COMPILER}
                   -I ${PROJECT_SOURCE_DIR}/lib/include -I ${PROJECT_SOURCE_DIR}/port/cortex-m
                   -I ${PROJECT_SOURCE_DIR}/port/cortex-m/app)
  set_tests_properties(docs_${page}_examples PROPERTIES LABELS unit)
endforeach()
