// closest_near: coherent queries along a trajectory, with the same result as closest().
// No state is kept between calls. The previous result only supplies a start face: the better of
// that face and closest()'s grid guess gives the upper bound U (along a trajectory usually the
// answer or its neighbour), and the same tree search with radius U then finds every face within
// U + tie_tol; the caches are warm from the previous query. Correctness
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
  near.clear();
  search(p, std::sqrt(start.d2), near);
  if (near.empty()) near.push_back(start);  // cannot happen: the start face is within U
  return choose(p, near);
}

}  // namespace strata
