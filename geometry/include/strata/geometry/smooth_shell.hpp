#pragma once
// The smooth shell map of a triangle mesh ("smooth" mode, docs/smooth-shell.md):
// lift (face, b, z) -> x = sum_k b_k (v_k + z n_k) with unit vertex normals n_k smoothed along
// the surface (the fibres), and its exact inverse inside a computed shell |z| <= thickness().
// Unlike the closest-point map, a point at constant z moves continuously across edges.
#include <memory>
#include <vector>

#include "strata/geometry/mesh.hpp"

namespace strata {

class SmoothShell {
 public:
  /// A point of the shell: face, barycentric coordinates in it (sum 1), height z.
  struct Point {
    int face = -1;
    Vec3 barycentric = Vec3::Zero();
    double z = 0;
  };

  /// Computes vertex normals, the shell thickness and the search structure.
  /// Throws strata::Error for an empty mesh, bad indices, non-finite vertices, or a
  /// vertex without normal; folds are repaired or reported (folded_faces()).
  explicit SmoothShell(const TriangleMesh& mesh);
  ~SmoothShell();
  SmoothShell(SmoothShell&&) noexcept;
  SmoothShell& operator=(SmoothShell&&) noexcept;

  /// x = sum_k b_k (v_k + z n_k) with the fibre directions n_k = vertex_normals(); normal =
  /// normalised sum_k b_k s_k with the surface normals s_k = surface_normals(). Defined for any z,
  /// invertible by project() for |z| <= thickness(). Throws for a bad face or barycentric.
  Lifted lift(int face, const Vec3& barycentric, double z) const;
  /// The lift at any height (docs/smooth-shell.md, "Above the shell"): lift(face, b, z) for
  /// |z| <= tau(b) = sum_k b_k far_start(v_k), which is >= thickness() and <= face_thickness(face);
  /// beyond, lift(face, b, +-tau) + (z -+ tau) N(b), N the normalised interpolation of the fibre
  /// directions vertex_normals(). Continuous in (face, b, z), across edges too; not invertible
  /// above tau. The normal returned is lift's. Same argument checks as lift.
  Lifted lift_far(int face, const Vec3& barycentric, double z) const;
  /// tau_k: the smallest face_thickness of the invertible faces around vertex k (the global
  /// thickness() if it has none).
  double far_start(int vertex) const;
  /// The unique (face, b, z) with lift(face, b, z) == p and |z| <= face_thickness(face); on shared
  /// edges/vertices the face with the most interior b (then the smallest index).
  /// Throws strata::Error if p is outside the shell (message gives thickness and distance).
  Point project(const Vec3& p) const;
  /// Same result as project(p), found by walking from previous (fast for trajectories).
  Point project_near(const Vec3& p, const Point& previous) const;

  /// Shell half-thickness within which lift/project are mutually inverse everywhere: the
  /// smallest face_thickness (see docs).
  double thickness() const;
  /// Half-thickness of the shell over one face: lift(face, b, z) is inverted by project for
  /// |z| <= face_thickness(face), as thick as the mesh allows near that face (0 for degenerate
  /// and folded faces). Throws strata::Error for a bad face.
  double face_thickness(int face) const;
  /// The fibre directions n_k, one per mesh vertex: the unit angle-weighted vertex normals
  /// smoothed along the surface over 5 % of the bounding-box diagonal (docs/smooth-shell.md,
  /// "Fibres"), repaired where they would fold.
  const std::vector<Vec3>& vertex_normals() const;
  /// The unit angle-weighted vertex normals (repaired where they fold): the normal lift reports.
  const std::vector<Vec3>& surface_normals() const;
  /// The two bounds thickness() is built from, before the safety factors (for reports).
  double jacobian_limit() const;  ///< smallest |z| at which some offset prism's Jacobian vanishes
  double overlap_limit() const;   ///< smallest |z| at which prisms of faces sharing no vertex may touch
  /// Pairs of faces sharing no vertex that intersect or come closer than 1 % of their
  /// shortest edge (self-intersecting meshes): left out of the overlap bound, so the map
  /// is not guaranteed to be a bijection near them.
  long intersecting_pairs() const;
  /// The faces of those pairs, ascending.
  const std::vector<int>& defect_faces() const;
  /// Faces with a corner whose vertex normal is at >= 90 degrees to the face even after
  /// repair (the mesh folds there): lift works, project never returns them, and the
  /// bijection is not guaranteed within their one-ring.
  const std::vector<int>& folded_faces() const;
  /// Unsigned Euclidean distance from p to the mesh (used in the outside-shell error).
  double distance(const Vec3& p) const;
  const TriangleMesh& mesh() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata
