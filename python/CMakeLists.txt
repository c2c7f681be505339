# The `lightplan` Python module (docs/python.md): pybind11 from Debian (pybind11-dev) over the
# application library, one layer above app/ like the executable. Built for the interpreter
# Debian's /usr/bin/python3 is (numpy, h5py and pytest live there), installed into its
# dist-packages by `cmake --install`.
# The interpreter and the install folder: cmake/PythonInstallDir.cmake (included before the
# framework, which is told the way from that folder to the bindir).
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)
file(GLOB _python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimization (the work is in the static libraries, compiled without it).
pybind11_add_module(lightplan_python NO_EXTRAS ${_python_sources})
set_target_properties(lightplan_python PROPERTIES OUTPUT_NAME lightplan
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
                      # Every library it needs is a system one: no RPATH to rewrite at install.
                      BUILD_WITH_INSTALL_RPATH ON)
target_link_libraries(lightplan_python PRIVATE lightplan_app)
# Shapes read through assimp run lightplan-import, found one folder up in the build tree and,
# installed, at LIGHTPLAN_MODULE_TO_BINDIR from the module (framework/shape/assimp_helper_path.cpp).
add_dependencies(lightplan_python lightplan_import)
# Calls between the libraries' functions bind inside the module (no PLT stub per call, as in the
# executable), and their symbols stay private to it.
target_link_options(lightplan_python PRIVATE -Wl,-Bsymbolic -Wl,--exclude-libs,ALL)

install(TARGETS lightplan_python LIBRARY DESTINATION "${LIGHTPLAN_PYTHON_INSTALL_DIR}" COMPONENT python)
# The module reads FBX, OBJ, ... through lightplan-import in the bindir, found from the module's
# own folder: `--component python` alone installs it too.
install(TARGETS lightplan_import RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT python)
