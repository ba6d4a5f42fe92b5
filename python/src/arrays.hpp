#pragma once
// NumPy array checks and allocation for the bindings. Every check throws strata::Error (Python:
// strata.Error) rather than letting a bad array reach the library.
#include <pybind11/numpy.h>

#include <string>

#include "strata/geometry/types.hpp"

namespace strata::python {

namespace py = pybind11;

/// C-contiguous float64 view of any array-like (a copy only if it is not already one).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Checks that `array` is (n, columns) with columns in [min_columns, max_columns] and every entry finite
/// with magnitude <= kMaxCoordinate; `name` labels the messages ("points", "coords").
void check_table(const DoubleArray& array, const std::string& name, py::ssize_t min_columns, py::ssize_t max_columns);

}  // namespace strata::python
