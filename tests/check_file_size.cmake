# Fails if a source file is longer than 400 lines, naming each: a file that long holds more than
# one thing (CONTRIBUTING.md, "Habits"; /work/shared/DESIGN.md's small-files rule). Counted: the
# C++ of the project's layers (framework/, strategies/, app/, python/), the studio page's ES
# modules (app/studio/web/*.js, the vendored minified uPlot left out: it is not ours to split)
# and every Python file of the analysis, the tests, the scripts and the notebooks' generator.
# One limit for all three languages: none of them reads better longer.
# Run by CTest (tests/CMakeLists.txt) as `cmake -DSOURCE_DIR=... -P check_file_size.cmake`.
set(_limit 400)
set(_globs)
foreach(_layer framework strategies app python)
  list(APPEND _globs "${SOURCE_DIR}/${_layer}/*.h" "${SOURCE_DIR}/${_layer}/*.cpp" "${SOURCE_DIR}/${_layer}/*.js"
       "${SOURCE_DIR}/${_layer}/*.py")
endforeach()
foreach(_dir analysis tests scripts notebooks benchmarks fuzz)
  list(APPEND _globs "${SOURCE_DIR}/${_dir}/*.py")
endforeach()
file(GLOB_RECURSE _files ${_globs})
list(FILTER _files EXCLUDE REGEX "\\.min\\.js$|/build/|/node_modules/")
set(_bad "")
foreach(_f IN LISTS _files)
  file(READ "${_f}" _text)  # file(STRINGS) would skip empty lines: count newlines, as wc -l
  string(REGEX MATCHALL "\n" _newlines "${_text}")
  list(LENGTH _newlines _n)
  if(_n GREATER _limit)
    file(RELATIVE_PATH _rel "${SOURCE_DIR}" "${_f}")
    list(APPEND _bad "${_rel}: ${_n} lines")
  endif()
endforeach()
list(LENGTH _files _count)
if(_bad)
  list(JOIN _bad "\n  " _msg)
  message(FATAL_ERROR "source files over ${_limit} lines (split them by what they hold):\n  ${_msg}")
endif()
message(STATUS "file size: none of ${_count} source files over ${_limit} lines")
