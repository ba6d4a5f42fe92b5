// closest_near: coherent queries along a trajectory, with the same result as closest().
// No state is kept between calls. The previous result only supplies a start face: the descent
// of closest() from the better of that face and closest()'s grid guess gives a tight upper bound
// U (the exact distance of a real face, usually the answer after 0-2 moves along a trajectory),
// and the same Embree search with radius U then finds every face within U + tie_tol. Correctness
// never depends on the hint; a stale hint (a jump, another trajectory) only costs time, and
// taking the grid guess too keeps the start never worse than closest()'s.
// Why no cache: a cache of faces certified by "uncached faces are farther than R - |p - p0|"
// must hold every face within the path travelled of the ball's rim, i.e. a cap of radius
// ~sqrt(2 h g) at height h; at the few-% heights of a fingertip approach that is thousands of
// faces, or (bounded to K faces) a certificate that lasts only a step or two. See
// docs/mesh-projection.md.
#include <cmath>

#include "internal/mesh_projector_impl.hpp"

namespace strata {

MeshPoint MeshProjector::Impl::coherent(const Vec3& p, const MeshPoint& previous) const {
  thread_local std::vector<detail::Candidate> near;
  detail::Candidate start = evaluate(p, int_of[previous.face]);
  const detail::Candidate guess = evaluate(p, grid_guess(p));
  if (guess.d2 < start.d2) start = guess;
  const detail::Candidate local = descend(p, start);
  near.clear();
  embree_query(p, std::sqrt(local.d2), near);
  if (near.empty()) near.push_back(local);  // cannot happen unless Embree misses the start face
  return choose(p, near);
}

}  // namespace strata
