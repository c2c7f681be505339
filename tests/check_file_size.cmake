# Fails if a source file of the project's layers (framework/, strategies/, app/) is longer than
# 400 lines, naming each: a file that long holds more than one thing (TEAM.md, "small files").
# Run by CTest (tests/CMakeLists.txt) as `cmake -DSOURCE_DIR=... -P check_file_size.cmake`.
set(_limit 400)
set(_bad "")
foreach(_layer framework strategies app)
  file(GLOB_RECURSE _files "${SOURCE_DIR}/${_layer}/*.h" "${SOURCE_DIR}/${_layer}/*.cpp")
  foreach(_f IN LISTS _files)
    file(READ "${_f}" _text)  # file(STRINGS) would skip empty lines: count newlines, as wc -l
    string(REGEX MATCHALL "\n" _newlines "${_text}")
    list(LENGTH _newlines _n)
    if(_n GREATER _limit)
      file(RELATIVE_PATH _rel "${SOURCE_DIR}" "${_f}")
      list(APPEND _bad "${_rel}: ${_n} lines")
    endif()
  endforeach()
endforeach()
if(_bad)
  list(JOIN _bad "\n  " _msg)
  message(FATAL_ERROR "source files over ${_limit} lines (split them by what they hold):\n  ${_msg}")
endif()
message(STATUS "file size: no source file over ${_limit} lines")
