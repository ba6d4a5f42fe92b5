// closest_near: coherent queries along a trajectory, with the same result as closest().
// No state is kept between calls. The previous result only supplies a start face: a descent
// over faces sharing the closest feature turns it into a tight upper bound U (the exact
// distance of a real face), and the exact double-precision BVH search with radius U then
// finds every face within U + tie_tol, exactly like closest() does. Correctness therefore
// never depends on the hint; a bad hint (a far face, another trajectory) only costs time, and
// the grid guess of closest() is also tried so that the bound is never worse than closest()'s.
#include <cmath>

#include "internal/mesh_projector_impl.hpp"

namespace strata {

MeshPoint MeshProjector::Impl::coherent(const Vec3& p, const MeshPoint& previous) const {
  thread_local std::vector<detail::Candidate> near;
  detail::Candidate start = evaluate(p, int_of[previous.face]);
  // The hint may be stale (a jump): keep the better of it and the grid's guess.
  const detail::Candidate guess = evaluate(p, grid_guess(p));
  if (guess.d2 < start.d2) start = guess;
  const detail::Candidate local = descend(p, start);
  near.clear();
  bvh_query(p, std::sqrt(local.d2), near);
  if (near.empty()) near.push_back(local);  // cannot happen: the search finds local's face again
  return choose(p, near);
}

}  // namespace strata
