# One test executable per tests/<area>/<unit>_test.cpp, linked against that area's library.
find_package(GTest REQUIRED)
include(GoogleTest)

# A test that runs the built program (it names GRASPBENCH_BINARY_DIR, directly or through support/cli_run.hpp)
# depends on the `graspbench` target, so building the test builds the program; without the program
# (GRASPBENCH_BUILD_APPS=OFF) such tests are left out and the libraries' own tests still build and run.
function(graspbench_add_tests dir library)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    string(REPLACE "/" "_" prefix ${dir})
    set(target ${prefix}_${name})
    file(READ ${src} text)
    string(REGEX MATCH "GRASPBENCH_BINARY_DIR|support/cli_run\\.hpp" runs_program "${text}")
    if(runs_program AND NOT TARGET graspbench)
      continue()
    endif()
    add_executable(${target} ${src})
    if(runs_program)
      add_dependencies(${target} graspbench)
    endif()
    target_link_libraries(${target} PRIVATE ${library} GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
    target_compile_definitions(${target} PRIVATE
      GRASPBENCH_SOURCE_DIR="${GRASPBENCH_SOURCE_DIR}"
      GRASPBENCH_BINARY_DIR="${CMAKE_BINARY_DIR}")
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()
endfunction()

graspbench_add_tests(common graspbench_common)
# The tree itself: which folder includes which (docs/architecture.md).
graspbench_add_tests(project graspbench_common)
graspbench_add_tests(sim/render graspbench_render)
graspbench_add_tests(sim graspbench_sim)
graspbench_add_tests(detector graspbench_detector)
if(TARGET graspbench_dsgd)
  graspbench_add_tests(dsgd graspbench_dsgd)
endif()
graspbench_add_tests(trials graspbench_trials)
# The program's own tests: its commands end to end (exit codes, messages, the documented examples).
graspbench_add_tests(apps graspbench_trials)
graspbench_add_tests(tools make_objects_lib)

# The build-info script test runs the same CMake that configured the build.
target_compile_definitions(common_build_info_test PRIVATE GRASPBENCH_CMAKE_COMMAND="${CMAKE_COMMAND}")

# The tree's layout: every C++ file formatted as .clang-format says (scripts/check-format.sh).
add_test(NAME format.check COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-format.sh ${CMAKE_SOURCE_DIR})

# Tests of the program run as users run it (and the CI gates). Not built with GRASPBENCH_BUILD_APPS=OFF.
if(TARGET graspbench)
  # The CI regression gate: a short seeded run of the default scene with the analytic detector, checked against
  # the committed baseline (one-sided test, docs/trials.md). Fails when the success rate drops significantly.
  add_test(NAME trials.regression_run
           COMMAND graspbench trials --scene ${CMAKE_SOURCE_DIR}/scenes/default.yaml --detector analytic --trials 40
                   --seed 1 --jobs 2 --no-thumbnails --overwrite --out ${CMAKE_BINARY_DIR}/test_output/regression)
  set_tests_properties(trials.regression_run PROPERTIES FIXTURES_SETUP trials_regression TIMEOUT 900)
  add_test(NAME trials.regression_check
           COMMAND graspbench check ${CMAKE_BINARY_DIR}/test_output/regression/summary.json
                   --baseline ${CMAKE_SOURCE_DIR}/tests/trials/data/regression_baseline_analytic40.json)
  set_tests_properties(trials.regression_check PROPERTIES FIXTURES_REQUIRED trials_regression)

  # docs/trials.md's worked example of the shake test, its command as written there (into a fresh folder of the
  # build tree): it must print the survivors and write them into summary.json and the report.
  set(GRASPBENCH_SHAKE_EXAMPLE_OUT ${CMAKE_BINARY_DIR}/test_output/shake_example)
  add_test(NAME docs.shake_example
           COMMAND sh -c "rm -rf '${GRASPBENCH_SHAKE_EXAMPLE_OUT}' && \"$0\" trials --scene '${CMAKE_SOURCE_DIR}/scenes/default.yaml' --detector analytic --trials 4 --shake --out '${GRASPBENCH_SHAKE_EXAMPLE_OUT}' | grep 'survived shake: [0-9]* of [0-9]* held' >/dev/null && grep -q '\"shake_survival\"' '${GRASPBENCH_SHAKE_EXAMPLE_OUT}/summary.json' && grep -q 'survived shake' '${GRASPBENCH_SHAKE_EXAMPLE_OUT}/report.html'"
                   $<TARGET_FILE:graspbench>)
  set_tests_properties(docs.shake_example PROPERTIES TIMEOUT 300)

  # docs/compare.md's worked example, its command as written there (into a fresh folder of the build tree).
  set(GRASPBENCH_COMPARE_EXAMPLE_OUT ${CMAKE_BINARY_DIR}/test_output/compare_example)
  add_test(NAME docs.compare_example
           COMMAND sh -c "rm -rf '${GRASPBENCH_COMPARE_EXAMPLE_OUT}' && \"$0\" compare --detectors analytic,random,oracle --scenes '${CMAKE_SOURCE_DIR}/scenes/default.yaml' --trials 20 --jobs 2 --out '${GRASPBENCH_COMPARE_EXAMPLE_OUT}' && test -s '${GRASPBENCH_COMPARE_EXAMPLE_OUT}/comparison.html' && grep -q 'oracle (ground truth: upper bound)' '${GRASPBENCH_COMPARE_EXAMPLE_OUT}/comparison.md'"
                   $<TARGET_FILE:graspbench>)
  set_tests_properties(docs.compare_example PROPERTIES TIMEOUT 600)

  # Every command of docs/*.md whose printed output the page shows, run in a scratch folder and compared with the
  # page (tests/docs/check_doc_examples.py, docs/hardening.md: Documented examples). Debian's python3 only.
  find_program(GRASPBENCH_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(GRASPBENCH_DEBIAN_PYTHON3)
    set(GRASPBENCH_DOC_EXAMPLE_TOOLS)
    if(TARGET make_objects)
      set(GRASPBENCH_DOC_EXAMPLE_TOOLS --make-objects $<TARGET_FILE:make_objects>)
    endif()
    add_test(NAME docs.examples
             COMMAND ${GRASPBENCH_DEBIAN_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/docs/check_doc_examples.py
                     $<TARGET_FILE:graspbench> ${CMAKE_SOURCE_DIR} ${GRASPBENCH_DOC_EXAMPLE_TOOLS})
    set_tests_properties(docs.examples PROPERTIES TIMEOUT 600)
  endif()

  # The same gate for the shipped DSGD model (assets/models, docs/training.md): perception, selection and execution
  # end to end, so a change that silently degrades the model's grasps fails `make test`.
  set(GRASPBENCH_SHIPPED_MODEL ${CMAKE_SOURCE_DIR}/assets/models/dsgd-cpu-small.dsgd)
  if(TARGET graspbench_dsgd AND EXISTS ${GRASPBENCH_SHIPPED_MODEL})
    add_test(NAME trials.dsgd_regression_run
             COMMAND graspbench trials --scene ${CMAKE_SOURCE_DIR}/scenes/default.yaml --detector dsgd
                     --model ${GRASPBENCH_SHIPPED_MODEL} --trials 40 --seed 1 --jobs 2 --no-thumbnails --overwrite
                     --out ${CMAKE_BINARY_DIR}/test_output/dsgd_regression)
    set_tests_properties(trials.dsgd_regression_run PROPERTIES FIXTURES_SETUP dsgd_regression TIMEOUT 900
                         ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
    add_test(NAME trials.dsgd_regression_check
             COMMAND graspbench check ${CMAKE_BINARY_DIR}/test_output/dsgd_regression/summary.json
                     --baseline ${CMAKE_SOURCE_DIR}/tests/trials/data/regression_baseline_dsgd40.json)
    set_tests_properties(trials.dsgd_regression_check PROPERTIES FIXTURES_REQUIRED dsgd_regression)
  endif()

  # Sharded trials through a real single-node Slurm cluster (docs/scaling.md): a 4-task array of the regression
  # gate's 40 trials, merged, must equal the gate's unsharded run record for record. Skipped (exit 77) with the
  # reason when Slurm cannot start here, e.g. without root.
  add_test(NAME slurm.cluster
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/slurm/slurm_cluster_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                   ${CMAKE_BINARY_DIR}/test_output/regression)
  set_tests_properties(slurm.cluster PROPERTIES FIXTURES_REQUIRED trials_regression SKIP_RETURN_CODE 77 TIMEOUT 900
                       LABELS slurm)
endif()
