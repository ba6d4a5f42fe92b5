#pragma once
// DriftlessSystem: x' = sum_i u_i f_i(x) — a list of vector fields with input names.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "strata/fictitious/vector_field.hpp"

namespace strata {

/// A drift-free control system x' = F(x) u on R^n.
class DriftlessSystem {
 public:
  /// An empty system on R^dim named `name` (dim >= 1).
  explicit DriftlessSystem(int dim, std::string name = "");
  /// A system from fields; input names default to the fields' names.
  DriftlessSystem(std::vector<VectorField> fields, std::string name = "");

  /// Appends a field (input name defaults to the field's name); throws on dimension mismatch.
  void add(VectorField field, std::string input_name = "");

  /// State dimension n.
  int dim() const { return dim_; }
  /// Number of inputs m.
  int inputs() const { return static_cast<int>(fields_.size()); }
  /// The system's name (e.g. a stratum label "S_123").
  const std::string& name() const { return name_; }
  /// Field i (0-based); throws if out of range.
  const VectorField& field(int i) const;
  /// All fields in input order.
  const std::vector<VectorField>& fields() const { return fields_; }
  /// Name of input i (0-based).
  const std::string& input_name(int i) const;
  /// All input names in order.
  const std::vector<std::string>& input_names() const { return names_; }
  /// Index of the input called `name`; throws strata::Error listing the known names.
  int input_index(std::string_view name) const;

  /// F(x): the n x m matrix whose columns are f_i(x).
  Eigen::MatrixXd matrix(const Eigen::VectorXd& x) const;
  /// x' = F(x) u; throws if u does not have m entries.
  Eigen::VectorXd velocity(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const;

 private:
  int dim_;
  std::string name_;
  std::vector<VectorField> fields_;
  std::vector<std::string> names_;
};

}  // namespace strata
