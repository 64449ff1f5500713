# libFuzzer targets, one per parser: fuzz_<format> (FENESTRA_FUZZ=ON, clang). Every object of the
# build carries ASan + UBSan + coverage instrumentation (cmake/FenestraSanitize.cmake); only these
# executables link libFuzzer's main. scripts/fuzz.sh builds and runs them; corpus/<format>/ holds the
# seeds (written by fuzz_make_seeds from the project's own writers and synth), regression/<format>/
# every input that once failed (replayed by fenestra_io_tests' FuzzRegression tests).
set(FENESTRA_FUZZ_TARGETS ply las laz pcd xyz obj off citygml cityjson citymodel offc project script image)
# The targets link fenestra_io (the image reader included), never fenestra_algo, so fuzzing never
# waits for the CGAL translation units.
foreach(format ${FENESTRA_FUZZ_TARGETS})
  add_executable(fuzz_${format} fuzz_${format}.cpp)
  target_link_libraries(fuzz_${format} PRIVATE fenestra_io fenestra_model)
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  fenestra_target_warnings(fuzz_${format})
endforeach()

# Seed writer: `fuzz_make_seeds DIR SOURCE_DIR` writes DIR/<format>/* (run by hand when a format grows;
# the output is committed under fuzz/corpus).
add_executable(fuzz_make_seeds make_seeds.cpp ${PROJECT_SOURCE_DIR}/src/algo/photo/facade_generator.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE fenestra_io fenestra_model)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(fuzz_make_seeds PRIVATE FENESTRA_SHARED_DATA="")  # io_test_util.h names it
fenestra_target_warnings(fuzz_make_seeds)

# CityGML is read by a module opened at run time (src/io/citygml_module.cpp): built with the fuzzers.
if(COMMAND fenestra_uses_io_modules)
  foreach(format ${FENESTRA_FUZZ_TARGETS})
    fenestra_uses_io_modules(fuzz_${format})
  endforeach()
  fenestra_uses_io_modules(fuzz_make_seeds)
endif()
