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
