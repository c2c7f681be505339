# The `lightplan` Python module (docs/python.md): pybind11 from Debian (pybind11-dev) over the
# application library, one layer above app/ like the executable. Built for the interpreter
# Debian's /usr/bin/python3 is (numpy, h5py and pytest live there), installed into its
# dist-packages by `cmake --install`.
# The first python3 on PATH may be another interpreter that cannot see Debian's packages.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
file(GLOB _python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimization (the work is in the static libraries, compiled without it).
pybind11_add_module(lightplan_python NO_EXTRAS ${_python_sources})
set_target_properties(lightplan_python PROPERTIES OUTPUT_NAME lightplan
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
                      # Every library it needs is a system one: no RPATH to rewrite at install.
                      BUILD_WITH_INSTALL_RPATH ON)
target_link_libraries(lightplan_python PRIVATE lightplan_app)
# Shapes read through assimp run lightplan-import, found one folder up in the build tree and in
# the bindir once installed (framework/shape/assimp_helper_path.cpp).
add_dependencies(lightplan_python lightplan_import)
# Calls between the libraries' functions bind inside the module (no PLT stub per call, as in the
# executable), and their symbols stay private to it.
target_link_options(lightplan_python PRIVATE -Wl,-Bsymbolic -Wl,--exclude-libs,ALL)

# `cmake --install` puts the module where that interpreter imports from: its site directory for
# the install prefix (Debian's /usr/bin/python3 with prefix /usr/local: /usr/local/lib/python3.11/
# dist-packages), asked of the interpreter itself so Debian's dist-packages scheme is kept. Kept
# relative to the prefix (lib/python3.11/dist-packages), so `cmake --install --prefix P` and
# DESTDIR move the module with everything else (tests/check_install.cmake installs into a scratch
# prefix; an absolute path sent its module into the machine's /usr/local).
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
install(TARGETS lightplan_python LIBRARY DESTINATION "${LIGHTPLAN_PYTHON_INSTALL_DIR}" COMPONENT python)
# The module reads FBX, OBJ, ... through lightplan-import in the bindir: `--component python` alone
# installs it too.
install(TARGETS lightplan_import RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT python)
