# graspbench_trials: joins sim and detector — frames to detector input, rectangles to grasp poses, the trial
# state machine, the batch runner, reports, datagen, merge and compare. The `graspbench` program is apps/graspbench.
file(GLOB TRIALS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(graspbench_trials STATIC ${TRIALS_SOURCES})
target_include_directories(graspbench_trials PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspbench_trials PUBLIC graspbench_sim graspbench_detector graspbench_build_info Threads::Threads
                                        PRIVATE nlohmann_json::nlohmann_json)
if(TARGET graspbench_dsgd)
  target_link_libraries(graspbench_trials PUBLIC graspbench_dsgd)
endif()
