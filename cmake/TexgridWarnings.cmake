# texgrid_warnings(target): the project's warning set, applied PRIVATE so it never leaks to users.
function(texgrid_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor
                                           -Wno-deprecated-declarations)
endfunction()
