# fenestra-cli: the headless batch front end. Links model + io + algo only (never render or app).
# Each sub-command lives in its own cmd_*.cpp and registers itself (cli_command.h).
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/city/*.cpp)
add_executable(fenestra-cli ${CLI_SOURCES})
target_link_libraries(fenestra-cli PRIVATE fenestra_algo fenestra_io fenestra_model CLI11::CLI11)
fenestra_target_warnings(fenestra-cli)
fenestra_uses_io_modules(fenestra-cli)
# The command files (main.cpp, cmd_*.cpp) are glue between CLI11 and the libraries that do the
# work, and CLI11 2.1 is header-only: at -O3 its header alone costs 13.6 s of compile per file,
# at -O1 7.4 s (one core, g++ 12). They compile at -O1 in optimised builds (−5 to −6 s per file,
# 12 files) and at -O0 in the sanitized build, where instrumenting CLI11 at -O1 made the CLI 207 s
# of the build; the work the commands call stays in the libraries, at the build's optimisation.
# city/ (the job planner's point loops) keeps the build's optimisation too.
file(GLOB CLI_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
if(FENESTRA_SANITIZE)
  set_source_files_properties(${CLI_COMMAND_SOURCES} TARGET_DIRECTORY fenestra-cli PROPERTIES COMPILE_OPTIONS -O0)
elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  set_source_files_properties(${CLI_COMMAND_SOURCES} TARGET_DIRECTORY fenestra-cli PROPERTIES COMPILE_OPTIONS -O1)
endif()
install(TARGETS fenestra-cli)
