# fenestra_model: the document (façades, shape tree, groups, sync-groups, selection, polygons),
# commands and the undo stack, actions, project files. Standard library + GLM + nlohmann-json only.
file(GLOB_RECURSE MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fenestra_model STATIC ${MODEL_SOURCES})
target_include_directories(fenestra_model PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fenestra_model PUBLIC glm::glm nlohmann_json::nlohmann_json)
fenestra_target_warnings(fenestra_model)
