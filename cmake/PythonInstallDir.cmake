# Where `cmake --install` puts the lightplan Python module (python/), decided before the framework
# is configured: the framework is told the way from that folder to the bindir
# (LIGHTPLAN_MODULE_TO_BINDIR, build_info.h), where an installed module finds lightplan-import.
#
# The module is built for the interpreter Debian's /usr/bin/python3 is (numpy, h5py and pytest
# live there); the first python3 on PATH may be another interpreter that cannot see Debian's packages.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)

# Its site directory for the install prefix (Debian's /usr/bin/python3 with prefix /usr/local:
# /usr/local/lib/python3.11/dist-packages), asked of the interpreter itself so Debian's
# dist-packages scheme is kept. Kept relative to the prefix (lib/python3.11/dist-packages), so
# `cmake --install --prefix P` and DESTDIR move the module with everything else
# (tests/check_install.cmake installs into a scratch prefix; an absolute path sent its module
# into the machine's /usr/local).
execute_process(
  COMMAND ${Python_EXECUTABLE} -c "import sys, sysconfig; p = sys.argv[1]; local = p == '/usr/local' and 'posix_local' in sysconfig.get_scheme_names(); print(sysconfig.get_path('platlib', 'posix_local') if local else sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': p, 'base': p}))" ${CMAKE_INSTALL_PREFIX}
  OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(_site_doc "Where cmake --install puts the lightplan Python module (relative: under the install prefix)")
cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${_site}" NORMALIZE _site_in_prefix)
if(_site_in_prefix)
  set(_site_absolute "${_site}")
  file(RELATIVE_PATH _site "${CMAKE_INSTALL_PREFIX}" "${_site}")
  # A tree configured before kept the absolute default in its cache: it moves to the relative one.
  if(LIGHTPLAN_PYTHON_INSTALL_DIR STREQUAL _site_absolute)
    set(LIGHTPLAN_PYTHON_INSTALL_DIR "${_site}" CACHE PATH "${_site_doc}" FORCE)
  endif()
endif()
set(LIGHTPLAN_PYTHON_INSTALL_DIR "${_site}" CACHE PATH "${_site_doc}")

# The way from the module's folder to the bindir (../../../bin), not the bindir itself: both
# move together under DESTDIR, `--prefix P` or a copied tree, and the installed module looked in
# the configured /usr/local/bin, not in the DESTDIR it was installed into.
cmake_path(ABSOLUTE_PATH LIGHTPLAN_PYTHON_INSTALL_DIR BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}" NORMALIZE
           OUTPUT_VARIABLE _module_dir)
file(RELATIVE_PATH LIGHTPLAN_MODULE_TO_BINDIR "${_module_dir}" "${CMAKE_INSTALL_FULL_BINDIR}")
