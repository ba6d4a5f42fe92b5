// P. Hall basis generation (degree by degree, Hall's admissibility rule) and Witt's formula.
#include "strata/fictitious/hall_basis.hpp"

namespace strata {

HallBasis::HallBasis(int generators, int max_degree) : generators_(generators), max_degree_(max_degree) {
  require(generators >= 1, "HallBasis: need at least one generator, got " + std::to_string(generators));
  require(max_degree >= 1, "HallBasis: max_degree must be >= 1, got " + std::to_string(max_degree));
  require(max_degree <= 20, "HallBasis: max_degree " + std::to_string(max_degree) + " is unreasonably large (<= 20)");
  for (int g = 0; g < generators; ++g) elements_.push_back({g, -1, -1, 1});
  // first[d] = index of the first element of degree d (elements are sorted by degree).
  std::vector<int> first(static_cast<std::size_t>(max_degree) + 2, 0);
  first[1] = 0;
  first[2] = generators;
  for (int d = 2; d <= max_degree; ++d) {
    // Every [H_i, H_j] with deg i + deg j = d, i < j (index order = Hall order).
    for (int di = 1; di < d; ++di) {
      const int dj = d - di;
      if (di > dj) break;  // i < j implies deg i <= deg j
      for (int i = first[static_cast<std::size_t>(di)]; i < first[static_cast<std::size_t>(di) + 1]; ++i) {
        for (int j = first[static_cast<std::size_t>(dj)]; j < first[static_cast<std::size_t>(dj) + 1]; ++j) {
          if (!(i < j)) continue;
          const HallElement& hj = elements_[static_cast<std::size_t>(j)];
          if (hj.generator < 0 && !(hj.left <= i)) continue;  // H_j = [H_l, H_r] needs H_l <= H_i
          elements_.push_back({-1, i, j, d});
        }
      }
    }
    first[static_cast<std::size_t>(d) + 1] = static_cast<int>(elements_.size());
  }
}

std::vector<int> HallBasis::count_per_degree() const {
  std::vector<int> c(static_cast<std::size_t>(max_degree_), 0);
  for (const auto& e : elements_) ++c[static_cast<std::size_t>(e.degree) - 1];
  return c;
}

std::string HallBasis::to_string(int i, const std::vector<std::string>& names) const {
  require(i >= 0 && i < size(), "HallBasis::to_string: index " + std::to_string(i) + " outside 0.." +
                                    std::to_string(size() - 1));
  const HallElement& e = elements_[static_cast<std::size_t>(i)];
  if (e.generator >= 0) {
    if (static_cast<int>(names.size()) > e.generator) return names[static_cast<std::size_t>(e.generator)];
    std::string g = "X";  // appends, not operator+ chains: GCC 12 -Wrestrict false positive
    g += std::to_string(e.generator + 1);
    return g;
  }
  std::string s = "[";
  s += to_string(e.left, names);
  s += ",";
  s += to_string(e.right, names);
  s += "]";
  return s;
}

std::vector<VectorField> HallBasis::fields(const std::vector<VectorField>& generator_fields) const {
  require(static_cast<int>(generator_fields.size()) == generators_,
          "HallBasis::fields: " + std::to_string(generator_fields.size()) + " fields given for a basis on " +
              std::to_string(generators_) + " generators");
  std::vector<VectorField> out;
  out.reserve(elements_.size());
  for (const auto& e : elements_) {
    if (e.generator >= 0) out.push_back(generator_fields[static_cast<std::size_t>(e.generator)]);
    else out.push_back(lie_bracket(out[static_cast<std::size_t>(e.left)], out[static_cast<std::size_t>(e.right)]));
  }
  return out;
}

long long witt_dimension(int generators, int degree) {
  require(generators >= 1 && degree >= 1, "witt_dimension: generators and degree must be >= 1");
  auto mobius = [](int n) {
    int result = 1;
    for (int p = 2; p * p <= n; ++p) {
      if (n % p == 0) {
        n /= p;
        if (n % p == 0) return 0;
        result = -result;
      }
    }
    if (n > 1) result = -result;
    return result;
  };
  long long sum = 0;
  for (int k = 1; k <= degree; ++k) {
    if (degree % k != 0) continue;
    long long power = 1;
    for (int e = 0; e < degree / k; ++e) power *= generators;
    sum += mobius(k) * power;
  }
  return sum / degree;
}

}  // namespace strata
