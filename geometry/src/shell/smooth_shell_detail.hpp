#pragma once
// Internal pieces of the smooth shell (not installed): a box BVH, the per-face
// inverse solve, the thickness computation and a boolean GJK test.
#include <array>
#include <functional>
#include <vector>

#include <Eigen/Geometry>

#include "strata/geometry/mesh.hpp"

namespace strata::smooth_detail {

/// Bounding-volume hierarchy over axis-aligned boxes (one per face), median split.
class BoxBvh {
 public:
  void build(const std::vector<Box3>& boxes);
  /// Calls visit(i) for every box i that contains p (in BVH order).
  void containing(const Vec3& p, const std::function<void(int)>& visit) const;
  /// Calls visit(i) for every box i that overlaps q.
  void overlapping(const Box3& q, const std::function<void(int)>& visit) const;
  /// Smallest dist(i) over all boxes; dist(i) must be >= the distance from p to box i.
  double nearest(const Vec3& p, const std::function<double(int)>& dist) const;

 private:
  struct Node {
    Box3 box;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int begin = 0, end = 0;     // leaf range in order_
  };
  int build_node(std::vector<int>& ids, int begin, int end, const std::vector<Box3>& boxes,
                 const std::vector<Vec3>& centers);
  std::vector<Node> nodes_;
  std::vector<int> order_;
  std::vector<Box3> boxes_;
};

/// The geometry of one face as the shell map sees it: x(b1, b2, z) =
/// v0 + b1 E1 + b2 E2 + z (n0 + b1 N1 + b2 N2).
struct FaceFrame {
  Vec3 v0, E1, E2, n0, N1, N2;
  bool degenerate = false;  // zero-area (collinear) triangle: skipped by project and thickness
  bool folded = false;      // a vertex normal at >= 90 degrees to the face: not invertible, skipped too
};

/// One solution of lift(face, b, z) == p.
struct FaceHit {
  Vec3 b = Vec3::Zero();  // barycentric (b0, b1, b2)
  double z = 0;
  double min_b = -1e300;  // min_k b_k: >= 0 inside the face
  bool found = false;
};

/// Solves p = x(b, z) on one face with |z| <= zmax: the plane condition is a cubic in z,
/// its real roots are bracketed and refined, b follows linearly, Newton polishes (b, z).
/// Among several roots keeps the most interior one. Deterministic given (frame, p, zmax).
FaceHit solve_face(const FaceFrame& f, const Vec3& p, double zmax);

/// Real roots of c0 + c1 s + c2 s^2 + c3 s^3 in [-1, 1], ascending.
std::vector<double> cubic_roots_unit(double c0, double c1, double c2, double c3);

/// True unless the convex hulls of the point sets are proven disjoint (boolean GJK;
/// conservative: touching or unresolved cases count as intersecting).
bool hulls_intersect(const std::array<Vec3, 6>& a, const std::array<Vec3, 6>& b, double eps);

/// The two bounds of the shell thickness (docs/smooth-shell.md).
struct ThicknessLimits {
  double jacobian = 0;  // smallest |z| with a vanishing prism Jacobian
  double overlap = 0;   // smallest |z| at which hulls of vertex-disjoint prisms meet (>= the value searched up to)
  double thickness = 0; // the result after safety factors and the cap: the smallest face thickness
  std::vector<double> face_thickness; // per face (0 for degenerate and folded faces): |z| <= it inverts
  long folded_faces = 0;        // faces with a folded corner (left out)
  long intersecting_pairs = 0;  // vertex-disjoint face pairs that intersect or nearly touch (left out)
  std::vector<int> defect_faces; // the faces of those pairs, ascending
};

/// Computes the limits; degenerate and folded faces are left out.
ThicknessLimits compute_thickness(const TriangleMesh& mesh, const std::vector<FaceFrame>& frames,
                                  const std::vector<Vec3>& normals, double diagonal);

/// min_k n . normals[k].
double min_dot(const Vec3& n, const std::vector<Vec3>& normals);
/// Unit direction maximising min_k n . normals[k] (centre of the smallest spherical cap
/// containing the unit normals), found among the candidates single / pair bisector /
/// triple equidistant direction; returns fallback if that is better.
Vec3 most_visible_direction(const std::vector<Vec3>& normals, const Vec3& fallback);

/// Prism box of one face for |z| <= t: the AABB of the six points v_k +- t n_k.
Box3 prism_box(const FaceFrame& f, double t);
std::array<Vec3, 6> prism_points(const FaceFrame& f, double t);

}  // namespace strata::smooth_detail

namespace strata::smooth_detail {

/// Geodesic scale of the fibre smoothing, as a fraction of the bounding-box diagonal.
constexpr double kFibreSmoothing = 0.05;
/// Most rounds of the smoothing (very dense meshes are then smoothed over a smaller scale).
constexpr int kMaxSmoothingRounds = 400;

/// Unit normals diffused over the mesh's edge graph: `rounds` = (radius / mean edge length)^2
/// (at most kMaxSmoothingRounds) rounds of n_v <- normalised (n_v + sum of the neighbours' n_w),
/// which spreads each normal over about `radius` along the surface, not across a thin part.
std::vector<Vec3> smoothed_normals(const TriangleMesh& mesh, const std::vector<Vec3>& normals, double radius);

/// tau_k: the smallest face_thickness of the invertible faces around each vertex (the smallest
/// positive one of all faces if none around it is).
std::vector<double> far_starts(const TriangleMesh& mesh, const std::vector<double>& face_thickness);

}  // namespace strata::smooth_detail
