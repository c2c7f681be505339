cmake_minimum_required(VERSION 3.22)
project(lightplan VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LIGHTPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIGHTPLAN_BENCHMARKS "Build the Google Benchmark programs" ON)
option(LIGHTPLAN_TESTS "Build the GoogleTest suites" ON)
option(LIGHTPLAN_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see docs/fuzzing.md)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  # No -march=native: results must be bit-identical on every machine CI may run on.
  add_compile_options(-O3)
endif()
if(LIGHTPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LIGHTPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LIGHTPLAN_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # Everything (framework, strategies, the CLI) gets coverage instrumentation and both sanitizers;
  # only the fuzz targets link libFuzzer's main (fuzz/CMakeLists.txt adds -fsanitize=fuzzer).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

add_subdirectory(framework)
add_subdirectory(strategies)
add_subdirectory(app)

add_executable(lightplan app/main.cpp)
target_link_libraries(lightplan PRIVATE lightplan_app)

if(LIGHTPLAN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIGHTPLAN_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(LIGHTPLAN_FUZZ)
  add_subdirectory(fuzz)
endif()
