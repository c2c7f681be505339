# libFuzzer targets (docs/fuzzing.md), built in the sanitizer tree (scripts/build.sh asan: clang,
# -DLIGHTPLAN_SANITIZE=ON -DLIGHTPLAN_FUZZ=ON). The top CMakeLists.txt compiles the libraries with
# -fsanitize=fuzzer-no-link (coverage) besides ASan and UBSan; the targets here are compiled and
# linked with -fsanitize=fuzzer, which adds libFuzzer's main.
#
# Adding a target: write fuzz/<name>_fuzzer.cpp (LLVMFuzzerTestOneInput calling lp::fuzz::run
# around the loader, see fuzz_common.h), add one line below, and seeds in fuzz/corpus/<name>/
# (fuzz/make_corpus.py). scripts/fuzz.sh runs every target listed here.
#
#   lightplan_fuzz_target(NAME [SOURCE file.cpp] [DEFINES D=V ...] [DICT file.dict])
#
# SOURCE defaults to NAME_fuzzer.cpp; DICT is a libFuzzer dictionary in fuzz/dict/.
# Every fuzz target, for `scripts/build.sh asan lightplan_fuzz_targets` (scripts/fuzz.sh).
add_custom_target(lightplan_fuzz_targets)
function(lightplan_fuzz_target name)
  cmake_parse_arguments(F "" "SOURCE;DICT" "DEFINES" ${ARGN})
  if(NOT F_SOURCE)
    set(F_SOURCE ${name}_fuzzer.cpp)
  endif()
  add_executable(fuzz_${name} ${F_SOURCE})
  add_dependencies(lightplan_fuzz_targets fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE lightplan_fuzz_common lightplan_app)
  target_compile_definitions(fuzz_${name} PRIVATE ${F_DEFINES})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(_dict "-")
  if(F_DICT)
    set(_dict "${CMAKE_CURRENT_SOURCE_DIR}/dict/${F_DICT}")
  endif()
  set_property(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} APPEND PROPERTY LIGHTPLAN_FUZZ_TARGETS
               "${name} $<TARGET_FILE:fuzz_${name}> ${_dict}")
endfunction()

add_library(lightplan_fuzz_common STATIC fuzz_common.cpp)
target_link_libraries(lightplan_fuzz_common PUBLIC lightplan_framework)
lightplan_instrument_for_fuzzing(lightplan_fuzz_common)

lightplan_fuzz_target(guide_png  SOURCE guide_fuzzer.cpp DEFINES LP_GUIDE_EXT=".png")
lightplan_fuzz_target(guide_jpeg SOURCE guide_fuzzer.cpp DEFINES LP_GUIDE_EXT=".jpg")
lightplan_fuzz_target(guide_tiff SOURCE guide_fuzzer.cpp DEFINES LP_GUIDE_EXT=".tif")
lightplan_fuzz_target(guide_exr  SOURCE guide_fuzzer.cpp DEFINES LP_GUIDE_EXT=".exr")
lightplan_fuzz_target(gltf       DICT gltf.dict)
lightplan_fuzz_target(glb        SOURCE gltf_fuzzer.cpp DEFINES LP_GLTF_NAME="fuzz.glb" DICT gltf.dict)
# FBX, OBJ, COLLADA, PLY, STL and 3DS in one target, the first byte picking the format.
lightplan_fuzz_target(assimp     DICT assimp.dict)
# Shapes through assimp (this target, and any config naming one) run lightplan-import, found one folder up.
add_dependencies(lightplan_fuzz_targets lightplan_import)
lightplan_fuzz_target(pattern    DICT pattern.dict)
lightplan_fuzz_target(json       DICT json.dict)
lightplan_fuzz_target(config     DICT config.dict)
lightplan_fuzz_target(studio     DICT studio.dict DEFINES LIGHTPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_sources(fuzz_studio PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/studio_wire.cpp)
# Differential: incremental scoring must equal full evaluation (shapes of every fill path).
lightplan_fuzz_target(incremental)
target_sources(fuzz_incremental PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/test_shapes.cpp
                                        ${PROJECT_SOURCE_DIR}/tests/support/incremental_program.cpp)

# Seed generator for fuzz/make_corpus.py (images through OpenImageIO, glTF through the tests'
# builder). A normal program: no libFuzzer main.
add_executable(lightplan_fuzz_seeds make_seeds.cpp ${PROJECT_SOURCE_DIR}/tests/support/gltf_builder.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/image_fixtures.cpp ${PROJECT_SOURCE_DIR}/tests/support/test_support.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(lightplan_fuzz_seeds PRIVATE lightplan_framework ZLIB::ZLIB)
target_compile_definitions(lightplan_fuzz_seeds PRIVATE LIGHTPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LIGHTPLAN_BINARY="$<TARGET_FILE:lightplan>")

# "name binary dict" per line, for scripts/fuzz.sh.
get_property(_targets DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTY LIGHTPLAN_FUZZ_TARGETS)
list(JOIN _targets "\n" _lines)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/targets.txt CONTENT "${_lines}\n")
