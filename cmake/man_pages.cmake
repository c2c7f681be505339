# Makes the man pages (help2man, from each command's --help) and the bash completion script
# (`lightplan completion`) from the built program, so both say what the binary does.
# Run as: cmake -DLIGHTPLAN=<binary> -DHELP2MAN=<help2man or empty> -DOUTDIR=<dir> -P man_pages.cmake
file(MAKE_DIRECTORY "${OUTDIR}/man1" "${OUTDIR}/completion" "${OUTDIR}/wrappers")
execute_process(COMMAND "${LIGHTPLAN}" completion OUTPUT_FILE "${OUTDIR}/completion/lightplan" RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "lightplan completion failed (${_rc})")
endif()
if(NOT HELP2MAN)
  message(STATUS "help2man not found: no man pages (install help2man)")
  return()
endif()
execute_process(COMMAND "${LIGHTPLAN}" --help OUTPUT_VARIABLE _help RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "lightplan --help failed (${_rc})")
endif()
# The general page, then one per command, named lightplan-COMMAND as git's are: help2man takes
# the page's name from the program's, so each command is run through a wrapper that gives it.
execute_process(COMMAND "${HELP2MAN}" --no-info --version-option=--version
                        "--name=fills a grey lighting plan with shape instances, animates and exports them"
                        -o "${OUTDIR}/man1/lightplan.1" "${LIGHTPLAN}" RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "help2man failed on lightplan --help (${_rc})")
endif()
# A ";" would split a CMake list item: the summaries take "," instead.
string(REPLACE ";" "," _help "${_help}")
string(REGEX MATCHALL "\n  [a-z]+ +[^\n]+" _lines "${_help}")
foreach(_line IN LISTS _lines)
  string(REGEX REPLACE "\n  ([a-z]+) +([^\n]+)" "\\1" _command "${_line}")
  string(REGEX REPLACE "\n  ([a-z]+) +([^\n]+)" "\\2" _summary "${_line}")
  set(_wrapper "${OUTDIR}/wrappers/lightplan-${_command}")
  # help2man names the page after the program its --version names.
  file(WRITE "${_wrapper}" "#!/bin/sh\nif [ \"$1\" = --version ]; then \"${LIGHTPLAN}\" --version | sed 's/^lightplan /lightplan-${_command} /'; exit; fi\n"
                           "exec \"${LIGHTPLAN}\" ${_command} \"$@\"\n")
  file(CHMOD "${_wrapper}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  execute_process(COMMAND "${HELP2MAN}" --no-info --version-option=--version "--name=${_summary}"
                          -o "${OUTDIR}/man1/lightplan-${_command}.1" "${_wrapper}" RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "help2man failed on lightplan ${_command} --help (${_rc})")
  endif()
endforeach()
