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
# OFF builds and tests the libraries alone: no `graspbench` program, and none of the tests that run it.
option(GRASPBENCH_BUILD_APPS "Build the graspbench program (apps/)" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitizer build (`make test-sanitize`, docs/hardening.md): every graspbench target with AddressSanitizer and
# UndefinedBehaviorSanitizer. Undefined behaviour aborts (no recovery), so a report fails the test that hit it.
option(GRASPBENCH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# Fuzzing build (`make fuzz`, clang only): the libraries get libFuzzer coverage instrumentation plus ASan and
# UBSan; tests/fuzz adds one libFuzzer program per parser. Debian's libraries stay uninstrumented.
option(GRASPBENCH_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(GRASPBENCH_SANITIZE OR GRASPBENCH_FUZZ)
  set(GRASPBENCH_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${GRASPBENCH_SANITIZER_FLAGS})
  add_link_options(${GRASPBENCH_SANITIZER_FLAGS})
endif()
if(GRASPBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRASPBENCH_FUZZ needs clang (CC=clang CXX=clang++), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Where shipped data lives; programs use it to find default assets.
set(GRASPBENCH_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs photo)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(detector)
add_subdirectory(trials)
if(GRASPBENCH_BUILD_APPS)
  add_subdirectory(apps)
endif()
add_subdirectory(tools)

if(GRASPBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(GRASPBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
