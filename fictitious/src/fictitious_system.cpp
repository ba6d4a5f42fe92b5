// Σ_f: per-stratum constant systems (eq. 2-3), field roles, the bottom system (eq. 6)
// and the checked Goodwine test.
#include "strata/fictitious/fictitious_system.hpp"

#include <cmath>

namespace strata {

FieldRole classify_field(const VectorField& field, const StateLayout& layout, const Eigen::VectorXd& x,
                         double tolerance) {
  layout.check_full(x, "classify_field");
  require(field.dim() == layout.dim(), "classify_field: field '" + field.name() + "' has dimension " +
                                           std::to_string(field.dim()) + ", expected " + std::to_string(layout.dim()));
  const Eigen::VectorXd f = field(x);
  for (int i = 0; i < layout.fingers(); ++i)
    if (std::abs(f(layout.z(i))) > tolerance) return FieldRole::MovingOff;
  return FieldRole::MovingOn;
}

std::vector<int> StratumSystem::moving_on() const {
  std::vector<int> r;
  for (std::size_t i = 0; i < roles.size(); ++i)
    if (roles[i] == FieldRole::MovingOn) r.push_back(static_cast<int>(i));
  return r;
}

std::vector<int> StratumSystem::moving_off() const {
  std::vector<int> r;
  for (std::size_t i = 0; i < roles.size(); ++i)
    if (roles[i] == FieldRole::MovingOff) r.push_back(static_cast<int>(i));
  return r;
}

FictitiousSystem::FictitiousSystem(int fingers) : layout_(fingers) {}

StratumSystem FictitiousSystem::stratum_system(const Stratum& stratum) const {
  require(stratum.fingers() == fingers(), "FictitiousSystem: stratum " + stratum.label() + " is for " +
                                              std::to_string(stratum.fingers()) + " fingers, the system has " +
                                              std::to_string(fingers()));
  const int n = layout_.dim();
  std::vector<int> coords;
  for (int k = 0; k < 6; ++k) coords.push_back(k);  // v_o^d, omega_o^d (u^1)
  for (int i : stratum.free_fingers()) {           // u_i^d, v_i^d, z_i^d of free fingers (u^2)
    coords.push_back(layout_.u(i));
    coords.push_back(layout_.v(i));
    coords.push_back(layout_.z(i));
  }
  DriftlessSystem sys(n, stratum.label());
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(coords.size()));
  for (std::size_t c = 0; c < coords.size(); ++c) {
    const std::string name = layout_.name(coords[c]);
    sys.add(VectorField::unit(n, coords[c], "e_" + name), name);
    f(coords[c], static_cast<Eigen::Index>(c)) = 1.0;
  }
  // Classify by computation at a point of the stratum (free fingers lifted by 1, so the
  // point lies in this stratum and not in a lower one).
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int i : stratum.free_fingers()) x(layout_.z(i)) = 1.0;
  std::vector<FieldRole> roles;
  for (const auto& field : sys.fields()) roles.push_back(classify_field(field, layout_, x));
  return StratumSystem{stratum, std::move(sys), std::move(coords), std::move(roles), std::move(f)};
}

std::vector<StratumSystem> FictitiousSystem::admissible_systems() const {
  std::vector<StratumSystem> out;
  for (const Stratum& s : admissible_strata(fingers())) out.push_back(stratum_system(s));
  return out;
}

DriftlessSystem FictitiousSystem::bottom_system() const {
  const int nb = layout_.bottom_dim();
  DriftlessSystem sys(nb, "bottom stratified fictitious system");
  for (int b = 0; b < nb; ++b) {
    const std::string name = layout_.bottom_name(b);
    sys.add(VectorField::unit(nb, b, "e_" + name), name);
  }
  return sys;
}

DriftlessSystem FictitiousSystem::bottom_system_embedded() const {
  const int n = layout_.dim();
  DriftlessSystem sys(n, "bottom stratified fictitious system (embedded)");
  for (int b = 0; b < layout_.bottom_dim(); ++b) {
    const int k = layout_.bottom_to_full(b);
    const std::string name = layout_.name(k);
    sys.add(VectorField::unit(n, k, "e_" + name), name);
  }
  return sys;
}

StratifiedControllabilityResult FictitiousSystem::controllability(const std::vector<Stratum>& strata,
                                                                  const Eigen::VectorXd& x0, bool require_nested,
                                                                  int depth, double tolerance) const {
  require(!strata.empty(), "FictitiousSystem::controllability: no strata given");
  layout_.check_full(x0, "FictitiousSystem::controllability");
  if (require_nested) {
    const Stratum at = Stratum::of_state(layout_, x0);
    require(at == strata.front(), "FictitiousSystem::controllability: x0 lies in " + at.label() +
                                      ", but the chain starts at " + strata.front().label());
    for (std::size_t k = 1; k < strata.size(); ++k)
      require(strata[k - 1].is_subset_of(strata[k]) && strata[k - 1] != strata[k],
              "FictitiousSystem::controllability: " + strata[k - 1].label() + " is not a proper subset of " +
                  strata[k].label() + "; list a nested chain, lowest stratum first");
  }
  std::vector<DriftlessSystem> systems;
  for (const Stratum& s : strata) systems.push_back(stratum_system(s).system);
  return stratified_controllability(systems, x0, depth, tolerance);
}

}  // namespace strata
