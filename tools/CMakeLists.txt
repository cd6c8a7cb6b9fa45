# Asset-authoring programs (not needed at run time).
find_package(assimp REQUIRED)

# make_objects_lib: the object-set generator's parts (mesh primitives, the families, assimp export, the checks on
# files read back, the object YAML), so its tests link them without the program. The generator writes meshes with
# assimp and measures silhouettes with OpenCV.
add_library(make_objects_lib STATIC
  make_objects/mesh_primitives.cpp
  make_objects/families.cpp
  make_objects/export.cpp
  make_objects/checks.cpp
  make_objects/object_yaml.cpp
  make_objects/generate.cpp)
target_include_directories(make_objects_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(make_objects_lib PUBLIC Eigen3::Eigen yaml-cpp assimp::assimp opencv_core opencv_imgproc)

add_executable(make_objects make_objects/main.cpp)
target_link_libraries(make_objects PRIVATE make_objects_lib CLI11::CLI11)
set_target_properties(make_objects PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)

# A golden test: regenerating with the default seed reproduces the committed assets byte for byte. The checks'
# own tests are tests/tools/. (tools/ is added before the top level enables testing, hence the call.)
if(GRASPBENCH_BUILD_TESTS)
  enable_testing()
  add_test(NAME make_objects.reproduces_assets
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/reproduces_assets.sh $<TARGET_FILE:make_objects>
                   ${PROJECT_SOURCE_DIR}/assets/objects ${CMAKE_CURRENT_BINARY_DIR}/objects_regen)
endif()
