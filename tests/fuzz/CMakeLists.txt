# libFuzzer programs, one per tests/fuzz/<name>_fuzz.cpp (docs/hardening.md). Configured only with
# -DGRASPBENCH_FUZZ=ON under clang; the top level then builds every graspbench library with coverage
# instrumentation, ASan and UBSan, and these link libFuzzer's main.
set(GRASPBENCH_FUZZ_TARGETS
  scene_fuzz:graspbench_sim
  object_fuzz:graspbench_sim
  urdf_fuzz:graspbench_sim
  urdf_object_fuzz:graspbench_sim
  dsgd_model_fuzz:graspbench_detector
  cornell_fuzz:graspbench_detector
  jacquard_fuzz:graspbench_detector
  predictions_fuzz:graspbench_detector
  exec_reply_fuzz:graspbench_detector
  camera_fuzz:graspbench_common)
add_custom_target(fuzz_targets)
foreach(entry ${GRASPBENCH_FUZZ_TARGETS})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 library)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${library})
  target_compile_definitions(${name} PRIVATE GRASPBENCH_SOURCE_DIR="${GRASPBENCH_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(fuzz_targets ${name})
endforeach()
