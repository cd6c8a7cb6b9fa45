# One test executable per tests/<area>/<unit>_test.cpp, linked against that area's library.
find_package(GTest REQUIRED)
include(GoogleTest)

function(graspbench_add_tests dir library)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    string(REPLACE "/" "_" prefix ${dir})
    set(target ${prefix}_${name})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE ${library} GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
    target_compile_definitions(${target} PRIVATE
      GRASPBENCH_SOURCE_DIR="${GRASPBENCH_SOURCE_DIR}"
      GRASPBENCH_BINARY_DIR="${CMAKE_BINARY_DIR}")
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()
endfunction()

graspbench_add_tests(sim/render graspbench_render)
graspbench_add_tests(sim graspbench_sim)
graspbench_add_tests(detector graspbench_detector)
if(TARGET graspbench_dsgd)
  graspbench_add_tests(dsgd graspbench_dsgd)
endif()
graspbench_add_tests(trials graspbench_trials)
