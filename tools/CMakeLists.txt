# Asset-authoring programs (not needed at run time).
find_package(assimp REQUIRED)

file(GLOB TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen yaml-cpp CLI11::CLI11)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
endforeach()

# The object-set generator writes meshes with assimp and measures silhouettes with OpenCV.
if(TARGET make_objects)
  target_link_libraries(make_objects PRIVATE assimp::assimp opencv_core opencv_imgproc)
endif()

# The generator's own checks, and a golden test: regenerating with the default seed reproduces the
# committed assets byte for byte. (tools/ is added before the top level enables testing, hence the call.)
if(GRASPBENCH_BUILD_TESTS AND TARGET make_objects)
  enable_testing()
  add_test(NAME make_objects.self_test COMMAND make_objects --self-test)
  add_test(NAME make_objects.reproduces_assets
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/reproduces_assets.sh $<TARGET_FILE:make_objects>
                   ${PROJECT_SOURCE_DIR}/assets/objects ${CMAKE_CURRENT_BINARY_DIR}/objects_regen)
endif()
