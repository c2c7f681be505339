find_package(GTest REQUIRED)
# zlib builds hand-made PNGs in image_test (OpenImageIO cannot write palette PNGs).
find_package(ZLIB REQUIRED)
include(GoogleTest)

# One GoogleTest binary for the C++ suites: every tests/*_test.cpp.
file(GLOB _test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(lightplan_tests ${_test_sources})
target_link_libraries(lightplan_tests PRIVATE lightplan_app GTest::gmock GTest::gtest GTest::gtest_main ZLIB::ZLIB)
target_compile_definitions(lightplan_tests PRIVATE
  LIGHTPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIGHTPLAN_BINARY="$<TARGET_FILE:lightplan>")
add_dependencies(lightplan_tests lightplan lightplan_import lightplan_docs)
# A helper whose import misbehaves on purpose, built beside the test binary (tests/assimp_isolate_test.cpp
# points the loader at it through LIGHTPLAN_IMPORT_HELPER).
add_executable(lightplan_fake_import fake_import_main.cpp)
target_link_libraries(lightplan_fake_import PRIVATE lightplan_framework)
target_link_options(lightplan_fake_import PRIVATE -Wl,--as-needed)
add_dependencies(lightplan_tests lightplan_fake_import)
lightplan_speed_up_tests(lightplan_tests)
include(${CMAKE_CURRENT_SOURCE_DIR}/test_labels.cmake)
lightplan_discover_labelled_tests(lightplan_tests)
# The label lists' check (tests/gtest_suites.cmake): a suite or test they name that the binary
# lacks stops the listing with an error naming it.
foreach(_stale IN ITEMS "CLI_SUITES=NoSuchSuite" "SCALE_TESTS=Blur.NoSuchTest" "OWN_TESTS=NoSuchSuite.Test")
  string(REGEX REPLACE "=.*" "" _key "${_stale}")
  add_test(NAME layers.label_lists_name_real_tests.${_key}
           COMMAND ${CMAKE_COMMAND} "-DTEST_EXECUTABLE=$<TARGET_FILE:lightplan_tests>"
                   "-DTEST_WORKING_DIR=${CMAKE_CURRENT_BINARY_DIR}"
                   "-DCTEST_FILE=${CMAKE_CURRENT_BINARY_DIR}/stale_${_key}.cmake" "-D${_stale}" "-DSTUDIO_PREFIX=Studio"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/gtest_suites.cmake)
  string(REGEX REPLACE ".*=" "" _name "${_stale}")
  set_tests_properties(layers.label_lists_name_real_tests.${_key} PROPERTIES LABELS "unit"
                       PASS_REGULAR_EXPRESSION "CMake Error.*names (the suite )?${_name}, which")
endforeach()

# The layering rule (framework ← strategies ← app), checked on the sources themselves.
add_test(NAME layers.no_upward_includes
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(layers.no_upward_includes PROPERTIES LABELS "unit")
# What the front ends share (app/jobs, app/sweep) says its warnings and progress through sinks, never prints.
add_test(NAME layers.shared_code_prints_nothing
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_shared_code_prints_nothing.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layers.shared_code_prints_nothing PROPERTIES LABELS "unit")
# What `cmake --install` installs (the README's install step).
add_test(NAME install.program_docs_man_pages_completion
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_BINARY_DIR}/install-test
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install.program_docs_man_pages_completion PROPERTIES LABELS "cli")
# No source file of those layers over 400 lines.
add_test(NAME layers.no_file_over_400_lines
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_file_size.cmake)
set_tests_properties(layers.no_file_over_400_lines PROPERTIES LABELS "unit")
# No function body in those layers over 80 lines (a brace counter in Python; it names each).
add_test(NAME layers.no_function_over_80_lines
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_function_length.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layers.no_function_over_80_lines PROPERTIES LABELS "unit")
# Every C++ source as .clang-format writes it (clang-format 14; `clang-format -i FILE` mends one).
add_test(NAME layers.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh --all)
set_tests_properties(layers.clang_format PROPERTIES LABELS "unit")

# The studio's page puts text in as text, never as HTML.
add_test(NAME studio.page_inserts_no_html
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_page_text.cmake)
set_tests_properties(studio.page_inserts_no_html PROPERTIES LABELS "studio")
# ESLint (pinned in tools/eslint, installed by npm ci into the build tree) over the page's modules.
add_test(NAME studio.page_lint
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/lint_studio_js.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tools/eslint)
set_tests_properties(studio.page_lint PROPERTIES LABELS "studio" TIMEOUT 300)

# The studio in a real browser (Debian's headless Chromium and Selenium: the whole page, and the page as a
# person uses it, tests/studio/page_test.py) and under load on
# loopback (tests/studio/). Each runs alone: the load test times the API, and all start servers.
foreach(_t IN ITEMS browser load page slow_clients)
  add_test(NAME studio.${_t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/studio/${_t}_test.py
                   ${CMAKE_BINARY_DIR}/studio-${_t} $<TARGET_FILE:lightplan>)
  set_tests_properties(studio.${_t} PROPERTIES RUN_SERIAL TRUE LABELS "studio;slow" TIMEOUT 300)
endforeach()
