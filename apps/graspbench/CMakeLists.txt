# graspbench: the command-line program. It parses flags into the libraries' options structs and calls them; one
# file per subcommand (commands.hpp lists them), command_helpers.* what several commands share.
file(GLOB GRASPBENCH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(graspbench ${GRASPBENCH_APP_SOURCES})
target_link_libraries(graspbench PRIVATE graspbench_trials CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(graspbench PRIVATE
  GRASPBENCH_VERSION="${PROJECT_VERSION}")
# The program lands at build/graspbench, as the docs say.
set_target_properties(graspbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
