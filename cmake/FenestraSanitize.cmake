# FENESTRA_SANITIZE: every target (ours, the tests, the apps) built with ASan + UBSan, any UBSan
# report fatal, so a ctest run in such a build dir has zero reports or fails (scripts/test.sh runs
# one in CI, docs/reliability.md). FENESTRA_FUZZ adds libFuzzer's coverage instrumentation to the
# same objects, so one clang build serves both the sanitized suite and the fuzz_<format> targets.
if(FENESTRA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FENESTRA_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  set(FENESTRA_SANITIZE ON CACHE BOOL "" FORCE)
endif()
if(FENESTRA_SANITIZE)
  set(_fenestra_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # -fsanitize=function flags calls through C callback pointers of libraries built without RTTI
    # (GLFW, Mesa); it is not a defect of the calls themselves.
    list(APPEND _fenestra_sanitizers -fno-sanitize=function)
  endif()
  add_compile_options(${_fenestra_sanitizers})
  add_link_options(${_fenestra_sanitizers})
  if(FENESTRA_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

# Called once all targets exist (top-level CMakeLists.txt). clang links the sanitizer runtimes into
# executables only; a shared module resolves them from the executable that opens it, so the
# module's -Wl,--no-undefined (src/io/CMakeLists.txt) cannot hold in a sanitized clang build.
function(fenestra_sanitize_fixups)
  if(NOT FENESTRA_SANITIZE OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT TARGET fenestra_citygml)
    return()
  endif()
  get_target_property(_opts fenestra_citygml LINK_OPTIONS)
  if(_opts)
    list(REMOVE_ITEM _opts -Wl,--no-undefined)
    set_target_properties(fenestra_citygml PROPERTIES LINK_OPTIONS "${_opts}")
  endif()
endfunction()
