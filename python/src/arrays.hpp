#pragma once
// NumPy array checks and allocation for the bindings. Every check throws strata::Error (Python:
// strata.Error) rather than letting a bad array reach the library.
#include <pybind11/numpy.h>

#include <string>

#include "strata/geometry/types.hpp"

namespace strata::python {

namespace py = pybind11;

/// C-contiguous, aligned float64 view of any array-like (a copy only if it is not already one).
/// Aligned too: a NumPy array's data may start at any byte (np.frombuffer at an offset, or the
/// chunks dask rebuilds from a message's frames on a worker), and reading those through a
/// double* is undefined behaviour (UBSan: "load of misaligned address" in check_table, under
/// tests/test_dask.py). c_style alone does not ask NumPy for alignment; with it, such an array is
/// copied once into an aligned one.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast |
                                            py::detail::npy_api::NPY_ARRAY_ALIGNED_>;

/// Checks that `array` is (n, columns) with columns in [min_columns, max_columns] and every entry finite
/// with magnitude <= kMaxCoordinate; `name` labels the messages ("points", "coords").
void check_table(const DoubleArray& array, const std::string& name, py::ssize_t min_columns, py::ssize_t max_columns);

}  // namespace strata::python
