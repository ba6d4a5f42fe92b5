#include "arrays.hpp"

#include <cmath>

#include "strata/geometry/error.hpp"
#include "strata/geometry/point_io.hpp"

namespace strata::python {

namespace {

std::string shape_text(const DoubleArray& array) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < array.ndim(); ++k) s += (k ? ", " : "") + std::to_string(array.shape(k));
  return s + (array.ndim() == 1 ? ",)" : ")");
}

}  // namespace

void check_table(const DoubleArray& array, const std::string& name, py::ssize_t min_columns, py::ssize_t max_columns) {
  const std::string columns =
      min_columns == max_columns ? std::to_string(min_columns)
                                 : std::to_string(min_columns) + " or " + std::to_string(max_columns);
  if (array.ndim() != 2 || array.shape(1) < min_columns || array.shape(1) > max_columns)
    throw Error(name + " must be an (n, " + columns + ") array, got shape " + shape_text(array));
  // The same rule as the command line's tables (point_io.hpp), with the entry named instead of a line.
  const double* data = array.data();
  const py::ssize_t cols = array.shape(1);
  for (py::ssize_t i = 0; i < array.shape(0) * cols; ++i)
    if (!(std::abs(data[i]) <= kMaxCoordinate))
      throw Error(name + "[" + std::to_string(i / cols) + ", " + std::to_string(i % cols) + "]: '" +
                  format_exact(data[i]) + "' is not a finite number of magnitude at most 1e18");
}

}  // namespace strata::python
