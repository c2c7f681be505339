# Writes CTEST_FILE: one CTest test per GoogleTest suite of TEST_EXECUTABLE (run by
# tests/test_labels.cmake after each build of the binary, as gtest_discover_tests would).
#
# Why a suite and not a test per process: the binary links OpenImageIO, whose Debian build loads
# 281 shared libraries, so a process costs 0.35 s to start (0.64 s under ASan) before any test
# runs: about half of the release tests' CPU time, by estimate, when each of 653 tests was its own
# process (benchmarks/RESULTS.md, "CI time"). A scale test keeps a process of its own (those measure time
# and memory, and are skipped alone under the sanitizers), and so does any test in OWN_TESTS (one
# that reads its own process's memory, which the suite's earlier tests would have touched).
#
# Inputs (-D): TEST_EXECUTABLE, TEST_WORKING_DIR, CTEST_FILE, and comma-separated CLI_SUITES,
# STUDIO_PREFIX, SCALE_TESTS and OWN_TESTS (full names).
cmake_minimum_required(VERSION 3.25)  # IN_LIST, as a -P script has no project policies
execute_process(COMMAND "${TEST_EXECUTABLE}" --gtest_list_tests
                WORKING_DIRECTORY "${TEST_WORKING_DIR}" OUTPUT_VARIABLE _out ERROR_VARIABLE _err
                RESULT_VARIABLE _rc TIMEOUT 60)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests failed (${_rc}): ${_err}")
endif()
string(REPLACE "," ";" _cli "${CLI_SUITES}")
string(REPLACE "," ";" _scale "${SCALE_TESTS}")
string(REPLACE "," ";" _own "${OWN_TESTS}")

# Suites in the order listed, each with its tests; parameterised names keep their '/'.
string(REPLACE ";" "\\;" _out "${_out}")
string(REPLACE "\n" ";" _lines "${_out}")
set(_suites "")
foreach(_line IN LISTS _lines)
  string(REGEX REPLACE " *#.*" "" _line "${_line}")  # "  # GetParam() = ..." comments
  if(_line MATCHES "^([^ ]+)\\.$")
    set(_suite "${CMAKE_MATCH_1}")
    list(APPEND _suites "${_suite}")
    set("_tests_${_suite}" "")
  elseif(_line MATCHES "^  ([^ ]+)$")
    list(APPEND "_tests_${_suite}" "${CMAKE_MATCH_1}")
  endif()
endforeach()

function(_label_of suite out)
  if(suite IN_LIST _cli)
    set(${out} cli PARENT_SCOPE)
  elseif(suite MATCHES "^${STUDIO_PREFIX}")
    set(${out} studio PARENT_SCOPE)
  else()
    set(${out} unit PARENT_SCOPE)
  endif()
endfunction()

set(_text "")
macro(_emit name filter label count)
  # 300 s a test as before, for a group up to 1200 s; ctest starts the dearest groups first
  # (a child process per CLI test makes those dearer) until it has measured them.
  math(EXPR _timeout "300 + 100 * (${count} - 1)")
  if(_timeout GREATER 1200)
    set(_timeout 1200)
  endif()
  set(_cost ${count})
  if("${label}" STREQUAL "cli")
    math(EXPR _cost "3 * ${count}")
  endif()
  string(APPEND _text "add_test([==[${name}]==] [==[${TEST_EXECUTABLE}]==] [==[--gtest_filter=${filter}]==])\n"
         "set_tests_properties([==[${name}]==] PROPERTIES LABELS ${label} TIMEOUT ${_timeout} COST ${_cost}"
         " WORKING_DIRECTORY [==[${TEST_WORKING_DIR}]==]")
  # A skip shows as one only where the process holds a single test: in a group, a skipped test
  # is a passed one to CTest (scripts/test.sh lists every skipped test after the run).
  if(${count} EQUAL 1)
    string(APPEND _text " SKIP_REGULAR_EXPRESSION [==[\\[  SKIPPED \\]]==]")
  endif()
  string(APPEND _text ")\n")
endmacro()

foreach(_suite IN LISTS _suites)
  _label_of("${_suite}" _label)
  set(_kept "")
  set(_excluded "")
  foreach(_test IN LISTS "_tests_${_suite}")
    if("${_suite}.${_test}" IN_LIST _scale)
      _emit("${_suite}.${_test}" "${_suite}.${_test}" scale 1)
      list(APPEND _excluded "${_suite}.${_test}")
    elseif("${_suite}.${_test}" IN_LIST _own)
      _emit("${_suite}.${_test}" "${_suite}.${_test}" ${_label} 1)
      list(APPEND _excluded "${_suite}.${_test}")
    else()
      list(APPEND _kept "${_test}")
    endif()
  endforeach()
  list(LENGTH _kept _n)
  if(_n EQUAL 0)
    continue()
  endif()
  set(_filter "${_suite}.*")
  if(_excluded)
    list(JOIN _excluded ":" _minus)
    string(APPEND _filter "-${_minus}")
  endif()
  _emit("${_suite}" "${_filter}" ${_label} ${_n})
endforeach()
# A name listed that no suite or test has is a list gone stale (one renamed): say so, rather than
# running it under the wrong label.
foreach(_name IN LISTS _cli)
  if(NOT _name IN_LIST _suites)
    message(FATAL_ERROR "tests/test_labels.cmake names the suite ${_name}, which ${TEST_EXECUTABLE} does not have")
  endif()
endforeach()
foreach(_name IN LISTS _scale _own)
  string(REGEX MATCH "^[^.]+" _suite "${_name}")
  string(REGEX REPLACE "^[^.]+\\." "" _test "${_name}")
  if(NOT _test IN_LIST "_tests_${_suite}")
    message(FATAL_ERROR "tests/test_labels.cmake names ${_name}, which ${TEST_EXECUTABLE} does not have")
  endif()
endforeach()
file(WRITE "${CTEST_FILE}" "${_text}")
