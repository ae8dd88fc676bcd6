# Decides FGC_BUILD_PYTHON (included from fgc/CMakeLists.txt): on by default when a Python 3
# interpreter with its development headers and pybind11 (Debian: pybind11-dev) are found.
# Debian's /usr/bin/python3 is preferred (it has python3-numpy and python3-pytest; a pyenv/venv
# python3 first on PATH may have neither); -DPython_EXECUTABLE=... picks another one.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
set(fgc_python_default OFF)
# Not in the sanitizer and fuzzing builds: an ASan-instrumented module cannot load into Debian's
# uninstrumented python3 (the ASan runtime must come first), and those builds test the C++.
if(Python_FOUND AND NOT FGC_SANITIZE AND NOT FGC_BUILD_FUZZERS)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(fgc_python_default ON)
  endif()
endif()
option(FGC_BUILD_PYTHON "Build the Python module fgc (fgc/python, pybind11)" ${fgc_python_default})
if(FGC_BUILD_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "FGC_BUILD_PYTHON=ON needs Python 3 (with headers) and pybind11 "
                      "(Debian: python3-dev pybind11-dev)")
endif()
# The interpreter the module is built for (tests/python runs pytest with it).
set(FGC_PYTHON_EXECUTABLE "${Python_EXECUTABLE}" CACHE INTERNAL "Python of the fgc module")
