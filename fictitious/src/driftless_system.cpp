// DriftlessSystem: bookkeeping of fields and input names, F(x) and F(x) u.
#include "strata/fictitious/driftless_system.hpp"

namespace strata {

DriftlessSystem::DriftlessSystem(int dim, std::string name) : dim_(dim), name_(std::move(name)) {
  require(dim >= 1, "DriftlessSystem: dimension must be >= 1, got " + std::to_string(dim));
}

DriftlessSystem::DriftlessSystem(std::vector<VectorField> fields, std::string name) : dim_(0), name_(std::move(name)) {
  require(!fields.empty(), "DriftlessSystem: give at least one field (or use the dimension constructor)");
  dim_ = fields.front().dim();
  for (auto& f : fields) add(std::move(f));
}

void DriftlessSystem::add(VectorField field, std::string input_name) {
  require(field.dim() == dim_, "DriftlessSystem '" + name_ + "': field '" + field.name() + "' has dimension " +
                                   std::to_string(field.dim()) + ", the system has " + std::to_string(dim_));
  if (input_name.empty()) input_name = field.name();
  names_.push_back(std::move(input_name));
  fields_.push_back(std::move(field));
}

const VectorField& DriftlessSystem::field(int i) const {
  require(i >= 0 && i < inputs(), "DriftlessSystem '" + name_ + "': input " + std::to_string(i) +
                                      " outside 0.." + std::to_string(inputs() - 1));
  return fields_[static_cast<std::size_t>(i)];
}

const std::string& DriftlessSystem::input_name(int i) const {
  require(i >= 0 && i < inputs(), "DriftlessSystem '" + name_ + "': input " + std::to_string(i) +
                                      " outside 0.." + std::to_string(inputs() - 1));
  return names_[static_cast<std::size_t>(i)];
}

int DriftlessSystem::input_index(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  std::string known;
  for (const auto& n : names_) known += (known.empty() ? "" : ", ") + n;
  throw Error("DriftlessSystem '" + name_ + "': no input named '" + std::string(name) + "'; inputs are: " + known);
}

Eigen::MatrixXd DriftlessSystem::matrix(const Eigen::VectorXd& x) const {
  Eigen::MatrixXd f(dim_, inputs());
  for (int i = 0; i < inputs(); ++i) f.col(i) = fields_[static_cast<std::size_t>(i)](x);
  return f;
}

Eigen::VectorXd DriftlessSystem::velocity(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const {
  require(u.size() == inputs(), "DriftlessSystem '" + name_ + "': input vector has " + std::to_string(u.size()) +
                                    " entries, the system has " + std::to_string(inputs()) + " inputs");
  Eigen::VectorXd xd = Eigen::VectorXd::Zero(dim_);
  for (int i = 0; i < inputs(); ++i)
    if (u(i) != 0.0) xd += u(i) * fields_[static_cast<std::size_t>(i)](x);
  return xd;
}

}  // namespace strata
