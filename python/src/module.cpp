// strata._core: the compiled half of the Python package (python/strata/__init__.py re-exports it).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "strata/geometry/error.hpp"
#include "strata/planner/planner.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "strata's projection kernel and planner (use the package strata, not this module)";
  // strata::Error becomes strata.Error, a ValueError: bad input, with the command line's message.
  const auto& error = pybind11::register_exception<strata::Error>(m, "Error", PyExc_ValueError);
  // strata::PlanNotFound (the search ended without a plan) becomes strata.PlanNotFound, a
  // strata.Error; registered after Error so that pybind11 tries it first.
  pybind11::register_exception<strata::PlanNotFound>(m, "PlanNotFound", error.ptr());
  strata::python::bind_object(m);
  strata::python::bind_plan(m);
}
