// strata._core: the compiled half of the Python package (python/strata/__init__.py re-exports it).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "strata/geometry/error.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "strata's projection kernel and planner (use the package strata, not this module)";
  // strata::Error becomes strata.Error, a ValueError: bad input, with the command line's message.
  pybind11::register_exception<strata::Error>(m, "Error", PyExc_ValueError);
  strata::python::bind_object(m);
  strata::python::bind_plan(m);
}
