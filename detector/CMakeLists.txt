# graspbench_detector: grasp rectangles, the detector interface and registry, baselines, the rectangle
# metric and dataset formats. No libtorch, no simulator.
file(GLOB DETECTOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(graspbench_detector STATIC ${DETECTOR_SOURCES})
target_include_directories(graspbench_detector PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(graspbench_detector PUBLIC graspbench_common ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json)
target_include_directories(graspbench_detector SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# graspbench_dsgd: DSGD and the TorchScript detector, training and evaluation. The only target that
# includes libtorch; its public headers are torch-free (pimpl).
if(GRASPBENCH_WITH_TORCH)
  find_package(Torch REQUIRED)
  find_package(OpenMP REQUIRED)  # libtorch's intra-op threads are an OpenMP team (dsgd/denormals.cpp)
  file(GLOB DSGD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/dsgd/*.cpp)
  add_library(graspbench_dsgd STATIC ${DSGD_SOURCES})
  target_include_directories(graspbench_dsgd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(graspbench_dsgd PUBLIC graspbench_detector
                                        PRIVATE ${TORCH_LIBRARIES} OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
  target_compile_definitions(graspbench_dsgd PUBLIC GRASPBENCH_HAVE_TORCH=1)
endif()
