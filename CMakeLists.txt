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
option(LIGHTPLAN_PYTHON "Build the `lightplan` Python module (python/, pybind11; docs/python.md)" ON)
option(LIGHTPLAN_FUZZ "Also build the libFuzzer targets in fuzz/ (clang and LIGHTPLAN_SANITIZE; docs/fuzzing.md)" OFF)
# CI's trees (scripts/test.sh, the release and asan presets) build with it, so a new warning fails
# there; off for everyone else, whose compiler may know warnings CI's GCC 12 and clang 14 do not.
option(LIGHTPLAN_WERROR "Treat compiler warnings as errors" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(LIGHTPLAN_WERROR)
  add_compile_options(-Werror)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  # No -march=native: results must be bit-identical on every machine CI may run on.
  add_compile_options(-O3)
endif()
if(LIGHTPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# One sanitizer tree serves the tests and the fuzz targets (scripts/build.sh asan): the libraries
# carry libFuzzer's coverage instrumentation (lightplan_instrument_for_fuzzing below), only the
# fuzz targets link libFuzzer's main (fuzz/CMakeLists.txt); the test binary and `lightplan` link
# normally (the sanitizer runtime defines the coverage hooks as no-ops there).
if(LIGHTPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LIGHTPLAN_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  if(NOT LIGHTPLAN_SANITIZE)
    message(FATAL_ERROR "LIGHTPLAN_FUZZ needs LIGHTPLAN_SANITIZE=ON: a fuzz target without ASan and UBSan finds only crashes")
  endif()
endif()
function(lightplan_instrument_for_fuzzing target)
  if(LIGHTPLAN_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

include(cmake/BuildSpeed.cmake)
include(cmake/Dependencies.cmake)
include(GNUInstallDirs)
if(LIGHTPLAN_PYTHON)
  include(cmake/PythonInstallDir.cmake)  # before the framework: it is told the way to the bindir
endif()

add_subdirectory(framework)
add_subdirectory(strategies)
add_subdirectory(app)
foreach(_lib IN ITEMS lightplan_framework lightplan_strategies lightplan_app)
  # Position-independent: the Python module (python/) links these static libraries into a shared
  # object. On x86-64 the linker relaxes the GOT loads of symbols the executables define
  # themselves, so the executables' code is unchanged in speed.
  set_target_properties(${_lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  lightplan_instrument_for_fuzzing(${_lib})
  lightplan_speed_up_library(${_lib})
endforeach()

add_executable(lightplan app/main.cpp)
target_link_libraries(lightplan PRIVATE lightplan_app)
# The importer's process (framework/shape/assimp_helper.h): assimp reads every FBX, OBJ, COLLADA,
# PLY, STL and 3DS file in it, one per process, started beside whichever program needs it. Only
# the libraries it uses are loaded (--as-needed): its start is part of every such shape's load.
add_executable(lightplan_import app/import_main.cpp)
set_target_properties(lightplan_import PROPERTIES OUTPUT_NAME lightplan-import)
target_link_libraries(lightplan_import PRIVATE lightplan_framework)
target_link_options(lightplan_import PRIVATE -Wl,--as-needed)
add_dependencies(lightplan lightplan_import)

if(LIGHTPLAN_PYTHON)
  add_subdirectory(python)
endif()
# Man pages and the bash completion script, made from the built program (cmake/man_pages.cmake),
# and what `cmake --install` puts where: the program and its importer, docs, man pages and completion.
find_program(HELP2MAN_PROGRAM help2man)
set(_generated_docs ${CMAKE_BINARY_DIR}/generated_docs)
add_custom_command(
  OUTPUT ${_generated_docs}/completion/lightplan
  COMMAND ${CMAKE_COMMAND} -DLIGHTPLAN=$<TARGET_FILE:lightplan> -DHELP2MAN=${HELP2MAN_PROGRAM}
          -DOUTDIR=${_generated_docs} -P ${PROJECT_SOURCE_DIR}/cmake/man_pages.cmake
  DEPENDS lightplan ${PROJECT_SOURCE_DIR}/cmake/man_pages.cmake
  COMMENT "Making the man pages and the bash completion from lightplan --help"
  VERBATIM)
add_custom_target(lightplan_docs ALL DEPENDS ${_generated_docs}/completion/lightplan)
install(TARGETS lightplan lightplan_import RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${_generated_docs}/man1/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1")
install(FILES ${_generated_docs}/completion/lightplan DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)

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
