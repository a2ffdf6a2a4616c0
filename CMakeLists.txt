cmake_minimum_required(VERSION 3.20)
project(grotto VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GROTTO_WERROR "Treat warnings as errors (CI)" OFF)
option(GROTTO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GROTTO_BUILD_BENCH "Build the Google Benchmark suite" ON)

# Every dependency is a Debian package; nothing is downloaded at configure or build time.
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)

add_library(grotto_warnings INTERFACE)
target_compile_options(grotto_warnings INTERFACE -Wall -Wextra -Wshadow -Wpedantic)
if(GROTTO_WERROR)
  target_compile_options(grotto_warnings INTERFACE -Werror)
endif()

# Layers link only downward: graph <- kernels <- nodes <- cli/editor (see STYLE.md section 1).
add_subdirectory(graph)
add_subdirectory(nodes/kernels)
add_subdirectory(nodes)
add_subdirectory(cli)

if(GROTTO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GROTTO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
