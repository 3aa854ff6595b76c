# texgrid_warnings(target): the project's warning set, applied PRIVATE so it never leaks to users.
function(texgrid_warnings target)
  # -Wshadow=local is GCC's spelling; clang (the fuzz build) would warn about the flag itself.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
                                           -Wnon-virtual-dtor -Wno-deprecated-declarations)
  # GCC 12 at -O2/-O3 warns about `"literal" + std::string&&` inside libstdc++ itself (a false
  # -Wrestrict: GCC bugs 105329, 105651, fixed in GCC 13).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
     AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()
