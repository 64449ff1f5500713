# FENESTRA_SANITIZE: every target of the product (libraries, modules, the apps) built with ASan +
# UBSan, any UBSan report fatal, so a ctest run in such a build dir has zero reports or fails
# (scripts/test.sh runs one in CI, docs/reliability.md). The test suites' own code is not
# instrumented (tests/CMakeLists.txt): it drives the instrumented code it tests. FENESTRA_FUZZ adds
# libFuzzer's coverage instrumentation to what a fuzz target can reach (model, io, the CityGML
# module, the fuzz_<format> files), so one clang build serves the sanitized suite and the fuzzers.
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
endif()

# Called once all targets exist (top-level CMakeLists.txt). clang links the sanitizer runtimes into
# executables only; a shared module resolves them from the executable that opens it, so the
# module's -Wl,--no-undefined (src/io/CMakeLists.txt) cannot hold in a sanitized clang build.
function(fenestra_sanitize_fixups)
  if(NOT FENESTRA_SANITIZE OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    return()
  endif()
  # Coverage counters only where the fuzzers run: in algo's CGAL units they cost 60 % of the compile
  # (sculpt_corefine_cgal, one core: 146 s with, 90 s without), and no fuzz target links algo.
  if(FENESTRA_FUZZ)
    foreach(target fenestra_model fenestra_io fenestra_citygml)
      if(TARGET ${target})
        target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
      endif()
    endforeach()
  endif()
  if(NOT TARGET fenestra_citygml)
    return()
  endif()
  get_target_property(_opts fenestra_citygml LINK_OPTIONS)
  if(_opts)
    list(REMOVE_ITEM _opts -Wl,--no-undefined)
    set_target_properties(fenestra_citygml PROPERTIES LINK_OPTIONS "${_opts}")
  endif()
endfunction()
