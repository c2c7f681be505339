# `cmake --install` into a scratch prefix puts the program, its man pages, the bash completion,
# the docs and the Python module where a Debian system looks for them, and nothing outside that
# prefix. Run by CTest as
# cmake -DBUILD_DIR=... -DPREFIX=... -DSOURCE_DIR=... -P check_install.cmake
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${PREFIX}" RESULT_VARIABLE _rc OUTPUT_QUIET)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${_rc})")
endif()
set(_expected bin/lightplan bin/lightplan-import share/bash-completion/completions/lightplan share/doc/lightplan/README.md
              share/doc/lightplan/options.md)
find_program(_help2man help2man)
if(_help2man)
  list(APPEND _expected share/man/man1/lightplan.1 share/man/man1/lightplan-optimize.1 share/man/man1/lightplan-studio.1)
endif()
# Every file it wrote is under the prefix (the Python module's folder once was absolute, so this
# test installed it into the machine's /usr/local/lib/python3.11/dist-packages).
file(STRINGS "${BUILD_DIR}/install_manifest.txt" _installed)
foreach(_f IN LISTS _installed)
  cmake_path(IS_PREFIX PREFIX "${_f}" NORMALIZE _inside)
  if(NOT _inside)
    message(FATAL_ERROR "cmake --install --prefix ${PREFIX} wrote outside the prefix: ${_f}")
  endif()
endforeach()
if(EXISTS "${BUILD_DIR}/python/CMakeFiles")  # built with the module (LIGHTPLAN_PYTHON)
  file(GLOB_RECURSE _module "${PREFIX}/lib/python3*/lightplan.*.so")
  if(NOT _module)
    message(FATAL_ERROR "cmake --install did not install the Python module under ${PREFIX}/lib/python3*")
  endif()
endif()
foreach(_f IN LISTS _expected)
  if(NOT EXISTS "${PREFIX}/${_f}")
    message(FATAL_ERROR "cmake --install did not install ${_f}")
  endif()
endforeach()
execute_process(COMMAND "${PREFIX}/bin/lightplan" --version RESULT_VARIABLE _rc OUTPUT_VARIABLE _out)
if(NOT _rc EQUAL 0 OR NOT _out MATCHES "^lightplan ")
  message(FATAL_ERROR "the installed lightplan does not run: ${_out}")
endif()
# The installed program finds its installed importer (beside it): an OBJ shape loads.
execute_process(COMMAND "${PREFIX}/bin/lightplan" optimize --guide "${SOURCE_DIR}/experiments/assets/strokes.png"
                        --shapes "${SOURCE_DIR}/tests/data/shapes/assimp/OBJ/box.obj" --size 32x24 --max-iterations 1
                        -o "${PREFIX}/run.h5"
                RESULT_VARIABLE _rc ERROR_VARIABLE _err OUTPUT_QUIET)
if(NOT _rc EQUAL 0 OR NOT EXISTS "${PREFIX}/run.h5")
  message(FATAL_ERROR "the installed lightplan does not load an OBJ shape: ${_err}")
endif()
file(REMOVE_RECURSE "${PREFIX}")
message(STATUS "install: ${_expected}")
