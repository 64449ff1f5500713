# Warnings for Fenestra's own targets only; third-party headers are included as SYSTEM by their
# imported targets, so -Wall -Wextra speaks about our code.
function(fenestra_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wshadow=local)  # gcc's spelling; clang has no =local
  endif()
  if(FENESTRA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
option(FENESTRA_WERROR "Treat warnings in Fenestra's own code as errors" OFF)
