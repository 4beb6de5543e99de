# One warning policy for every target in the project.
set(RATTLE_WARNINGS -Wall -Wextra -Wconversion -Wsign-conversion -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wdouble-promotion -Wundef -Werror)
function(rattle_warnings target)
  target_compile_options(${target} PRIVATE ${RATTLE_WARNINGS})
endfunction()
