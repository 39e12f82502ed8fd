# Warnings for the project's own targets: amesh_warnings(target)
function(amesh_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                         -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion-null)
  # GCC 12 at -O3 reports -Wrestrict / -Wstringop-overflow inside libstdc++'s std::string
  # concatenation (GCC bugs 105329 and 105651): false positives in the library's own code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-stringop-overflow)
  endif()
endfunction()
