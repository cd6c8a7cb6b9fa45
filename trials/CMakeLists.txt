# graspbench_trials: joins sim and detector — frames to detector input, rectangles to grasp poses,
# the trial state machine, the batch runner, reports, datagen — and the `graspbench` program.
file(GLOB TRIALS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER TRIALS_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(graspbench_trials STATIC ${TRIALS_SOURCES})
target_include_directories(graspbench_trials PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspbench_trials PUBLIC graspbench_sim graspbench_detector graspbench_build_info Threads::Threads
                                        PRIVATE nlohmann_json::nlohmann_json)
if(TARGET graspbench_dsgd)
  target_link_libraries(graspbench_trials PUBLIC graspbench_dsgd)
endif()
target_compile_definitions(graspbench_trials PRIVATE
  GRASPBENCH_SOURCE_DIR="${GRASPBENCH_SOURCE_DIR}" GRASPBENCH_VERSION="${PROJECT_VERSION}")

add_executable(graspbench ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
target_link_libraries(graspbench PRIVATE graspbench_trials CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(graspbench PRIVATE
  GRASPBENCH_SOURCE_DIR="${GRASPBENCH_SOURCE_DIR}" GRASPBENCH_VERSION="${PROJECT_VERSION}")
# The program lands at build/graspbench, as the docs say.
set_target_properties(graspbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
