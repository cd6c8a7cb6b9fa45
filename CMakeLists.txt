cmake_minimum_required(VERSION 3.22)
project(graspbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRASPBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRASPBENCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GRASPBENCH_WITH_TORCH "Build the libtorch detectors (DSGD, TorchScript)" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Where shipped data lives; programs use it to find default assets.
set(GRASPBENCH_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(detector)
add_subdirectory(trials)
add_subdirectory(tools)

if(GRASPBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
