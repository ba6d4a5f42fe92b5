#pragma once
// The parts of the module strata._core, each in its own file.
#include <pybind11/pybind11.h>

namespace strata::python {

void bind_object(pybind11::module_& m);  // object_bindings.cpp
void bind_plan(pybind11::module_& m);    // plan_bindings.cpp

}  // namespace strata::python
