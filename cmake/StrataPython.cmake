# The Python module (python/): on by default when a Python 3 interpreter with its headers and
# pybind11 are found. Debian's /usr/bin/python3 is preferred when present, because that is the
# interpreter scripts/setup-debian.sh installs NumPy, pytest and Dask for (an unrelated python3
# earlier on PATH, e.g. pyenv's, would lack them); pass -DPython3_EXECUTABLE=... to choose another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(strata_python_default ON)
else()
  set(strata_python_default OFF)
endif()
option(STRATA_PYTHON "Build the Python module strata (pybind11, NumPy)" ${strata_python_default})
if(STRATA_PYTHON AND NOT (Python3_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "strata: STRATA_PYTHON needs Python 3 with its headers and pybind11 "
                      "(Debian: apt-get install python3-dev pybind11-dev python3-pybind11, or scripts/setup-debian.sh)")
endif()
