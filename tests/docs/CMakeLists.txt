# Generated text kept in the docs (tables from the DBC, a program's --help): each page's
# `<!-- generated: COMMAND -->` sections must equal what COMMAND prints now
# (tools/docgen/docsections.py; `--write PAGE` rewrites them).
foreach(page bus daemon)
  add_test(NAME docs_${page}_generated
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/docgen/docsections.py --check
                   ${PROJECT_SOURCE_DIR}/docs/${page}.md --path $<TARGET_FILE_DIR:rattlemon>)
  set_tests_properties(docs_${page}_generated PROPERTIES LABELS unit)
endforeach()
