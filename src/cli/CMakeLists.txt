# fenestra-cli: the headless batch front end. Links model + io + algo only (never render or app).
# Each sub-command lives in its own cmd_*.cpp and registers itself (cli_command.h).
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/city/*.cpp)
add_executable(fenestra-cli ${CLI_SOURCES})
target_link_libraries(fenestra-cli PRIVATE fenestra_algo fenestra_io fenestra_model CLI11::CLI11)
fenestra_target_warnings(fenestra-cli)
fenestra_uses_io_modules(fenestra-cli)
install(TARGETS fenestra-cli)
