# Table generators (host only; their output is committed under lib/src).
add_executable(gen_rebound_table gen_rebound_table.c)
target_link_libraries(gen_rebound_table PRIVATE rattle_ref m)
rattle_warnings(gen_rebound_table)
target_compile_options(gen_rebound_table PRIVATE -O2)
