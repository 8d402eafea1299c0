# The Python module `revmesh` (docs/python.md): the pybind11 extension revmesh._revmesh on
# the same libraries as the command line, and the pure-Python package around it. The build
# tree's build/python is a complete package directory (PYTHONPATH=build/python); `cmake
# --install` puts the package where REVMESH_PYTHON_INSTALL_DIR says.
#
# The interpreter is Debian's /usr/bin/python3 unless REVMESH_PYTHON says otherwise: its
# numpy, meshio, pytest and hypothesis are Debian packages (scripts/setup.sh), and a
# python3 found first on PATH (pyenv, a virtualenv) may have none of them.
set(REVMESH_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
set(Python3_EXECUTABLE ${REVMESH_PYTHON})
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)

pybind11_add_module(_revmesh NO_EXTRAS revmesh_module.cpp)  # NO_EXTRAS: no LTO, no strip
target_link_libraries(_revmesh PRIVATE revmesh_remesh revmesh_generators)
set(REVMESH_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set_target_properties(_revmesh PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${REVMESH_PYTHON_DIR}/revmesh)

# The pure-Python files, copied next to the extension at build time.
set(_revmesh_py __init__.py _trace.py strategies.py)
set(_revmesh_py_out)
foreach(_f ${_revmesh_py})
  add_custom_command(OUTPUT ${REVMESH_PYTHON_DIR}/revmesh/${_f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/revmesh/${_f}
      ${REVMESH_PYTHON_DIR}/revmesh/${_f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/revmesh/${_f})
  list(APPEND _revmesh_py_out ${REVMESH_PYTHON_DIR}/revmesh/${_f})
endforeach()
add_custom_target(revmesh_python ALL DEPENDS ${_revmesh_py_out} _revmesh)

# Install beside the interpreter's own packages for this prefix: with the default prefix
# /usr/local, Debian's python3 finds lib/python3.X/dist-packages there.
# (With the prefix /usr, Debian's own place is lib/python3/dist-packages.)
set(REVMESH_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE PATH "where `cmake --install` puts the revmesh package (relative to the prefix)")
install(TARGETS _revmesh LIBRARY DESTINATION ${REVMESH_PYTHON_INSTALL_DIR}/revmesh)
foreach(_f ${_revmesh_py})
  install(FILES revmesh/${_f} DESTINATION ${REVMESH_PYTHON_INSTALL_DIR}/revmesh)
endforeach()

if(BUILD_TESTING)
  # pytest under the same interpreter, on the build tree's package.
  add_test(NAME python COMMAND ${REVMESH_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES LABELS unit TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${REVMESH_PYTHON_DIR};REVMESH_BINARY_DIR=${PROJECT_BINARY_DIR};REVMESH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;${REVMESH_PYTHON_ENV}")
endif()
