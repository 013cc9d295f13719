# The Python module `ctamp` (pybind11), built into <build>/python for the tests
# and installed into <prefix>/lib/python3/dist-packages (Debian's layout).
# Not in sanitizer or fuzz builds: the interpreter is not instrumented.
set(CTAMP_PYTHON_MODULE_DIR "" PARENT_SCOPE)
if(NOT CTAMP_PYTHON OR NOT TARGET ctamp::viewer OR CTAMP_SANITIZE OR CTAMP_FUZZ)
  return()
endif()
# Debian's interpreter, whose packages (python3-numpy, python3-pytest) scripts/deps.sh
# installs, before any other on the PATH (pyenv, a venv) unless one is asked for.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "ctamp: Python 3 or pybind11 not found: no Python module (Debian: python3-dev pybind11-dev)")
  return()
endif()
# NO_EXTRAS: no link-time optimisation (a minute of serial linking for nothing measurable).
pybind11_add_module(ctamp_python NO_EXTRAS module.cpp bind_errors.cpp bind_solution.cpp bind_scene.cpp bind_task.cpp
                    bind_execution.cpp)
set_target_properties(ctamp_python PROPERTIES OUTPUT_NAME ctamp
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
                      INSTALL_RPATH "$ORIGIN/../.." CXX_VISIBILITY_PRESET hidden)
target_link_libraries(ctamp_python PRIVATE ctamp::tamp ctamp::execution ctamp::viewer ctamp_build_flags)
set(CTAMP_PYTHON_MODULE_DIR ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
if(CTAMP_INSTALL)
  install(TARGETS ctamp_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
endif()
