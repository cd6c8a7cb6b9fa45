# graspbench_common: the pieces every library shares (content hashing, atomic file replacement, portable random
# variates, the camera.json format, the worker pool). The lowest target: it depends on no other graspbench library, so both
# sim and detector use it without detector ever seeing sim.
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(graspbench_common STATIC ${COMMON_SOURCES})
target_include_directories(graspbench_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(graspbench_common PUBLIC nlohmann_json::nlohmann_json Threads::Threads)

# graspbench_build_info: the commit and dirty flag of the sources, regenerated at every build (not only at
# configure time), so a binary cannot report the commit of a later checkout. Kept apart from graspbench_common
# so that a new commit recompiles one file and relinks only the programs that record provenance.
find_package(Git QUIET)
set(GRASPBENCH_BUILD_INFO_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(graspbench_build_info_source ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${GRASPBENCH_BUILD_INFO_SOURCE}
          -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${GRASPBENCH_BUILD_INFO_SOURCE}
  COMMENT "Recording the source revision"
  VERBATIM)
add_library(graspbench_build_info STATIC ${GRASPBENCH_BUILD_INFO_SOURCE})
add_dependencies(graspbench_build_info graspbench_build_info_source)
target_link_libraries(graspbench_build_info PUBLIC graspbench_common)
