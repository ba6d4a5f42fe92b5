#pragma once
// Private state of MeshProjector, shared by the mesh_projector*.cpp files.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "closest_point_triangle.hpp"
#include "distance_tree.hpp"
#include "strata/geometry/mesh_projector.hpp"

namespace strata {

namespace detail {

/// One face evaluated exactly: squared distance, foot point and feature.
struct Candidate {
  double d2 = std::numeric_limits<double>::infinity();
  int face = -1;
  TrianglePoint tp{Vec3::Zero(), Vec3::Zero(), Feature::face};
};

/// Node of the winding-number hierarchy (clusters of faces with a dipole far field).
struct WindingNode {
  Vec3 lo, hi;       ///< bounds
  Vec3 center;       ///< area-weighted centroid
  Vec3 dipole;       ///< sum of area * unit normal (vector area)
  double radius;     ///< max distance from center to a vertex in the cluster
  int left = -1, right = -1;  ///< children, -1 for a leaf
  int begin = 0, end = 0;     ///< leaf: range in WindingTree::order
};

struct WindingTree {
  std::vector<WindingNode> nodes;
  std::vector<int> order;  ///< face indices, leaves hold contiguous ranges
};

}  // namespace detail

struct MeshProjector::Impl {
  TriangleMesh mesh;
  MeshReport report;
  SignRule rule = SignRule::winding_number;
  Box3 box;
  double diag = 0;
  double tie_tol = 0;  ///< faces closer than best + tie_tol are ties (smallest index wins)

  // Faces are stored internally in the distance tree's leaf order, so that every tree node is a
  // contiguous range and one query touches nearby memory; orig_of / int_of translate to and
  // from the caller's face indices.
  std::vector<std::array<int, 3>> faces;          ///< internal order
  std::vector<int> orig_of, int_of;
  std::vector<std::array<Vec3, 3>> tri;          ///< vertex positions per face (locality)
  std::vector<int> vf_start, vf_faces;            ///< vertex -> incident faces (CSR)

  // Sign: angle-weighted pseudo-normals (Baerentzen & Aanaes 2005), unit length.
  std::vector<Vec3> face_normal, vertex_normal;
  std::vector<std::array<Vec3, 3>> edge_normal;   ///< edge k of face f = (faces[f][k], faces[f][k+1])
  // Built on first use (winding_tree()): clean meshes take their sign from pseudo-normals and
  // need it only for the public winding_number() (832k faces: 0.4 s of the construction).
  mutable detail::WindingTree winding;
  mutable std::once_flag winding_once;
  const detail::WindingTree& winding_tree() const;
  // Closed, manifold, oriented meshes that self-intersect: w is an integer off the surface, so
  // the side of p is read from the face's label, w just outside it (build_side_labels).
  static constexpr int kNoLabel = std::numeric_limits<int>::min();
  std::vector<int> side_label;       ///< per internal face; kNoLabel near a defect (or empty: unused)
  std::vector<char> vertex_labelled; ///< every incident face has a label
  std::vector<std::array<int, 3>> edge_face;  ///< face across edge k of f (closed manifold meshes)
  std::vector<Vec3> crossing_reference;  ///< per face: a point with w = label just outside it, NaN if none
  bool edge_labelled(int f, int k) const {
    return side_label[f] != kNoLabel && side_label[edge_face[f][k]] != kNoLabel;
  }

  detail::DistanceTree tree;  ///< over internal face indices (leaf ranges index faces / tri); its origin is the box centre

  // Grid of nearest faces for the initial radius, filled on first use (grid_guess).
  static constexpr int kUnknownCell = -1;
  Vec3 grid_lo = Vec3::Zero(), grid_cell = Vec3::Ones();
  std::array<int, 3> grid_dims{1, 1, 1};
  mutable std::unique_ptr<std::atomic<int>[]> grid_face;  ///< face nearest each cell's centre, or kUnknownCell

  std::uint64_t id = 0;  ///< unique per projector (keyed the former per-thread cache of closest_near)

  /// Exact evaluation of face f.
  detail::Candidate evaluate(const Vec3& p, int f) const {
    const auto& t = tri[f];
    detail::Candidate c;
    c.face = f;
    c.tp = detail::closest_point_on_triangle(p, t[0], t[1], t[2]);
    c.d2 = (p - c.tp.point).squaredNorm();
    return c;
  }

  /// mesh, report, rule, box, diag, tie_tol and a new id (the start of every construction).
  void set_up(TriangleMesh input, MeshReport input_report);
  void build_grid();
  void build_sign();
  void build_side_labels();
  void build_crossing_references();
  /// Centroid of face f + h * its normal, if f is strictly the closest face there (else nullopt).
  std::optional<Vec3> point_just_outside(int f, double h) const;
  /// w(p) for a closed mesh by exact crossings from a labelled face next to the foot face;
  /// nullopt if there is none or the segment is degenerate.
  std::optional<int> winding_by_crossings(const Vec3& p, int foot_face) const;
  /// Inside test by the winding-number rule: face labels where they apply, else w(p) > 1/2.
  bool inside_by_winding(const Vec3& p, const detail::Candidate& c, const Vec3& pseudo) const;
  /// Nearest face of the grid cell of p (an upper bound for the distance).
  int grid_guess(const Vec3& p) const;
  /// The face nearest the centre of grid cell i (smallest index among ties).
  int nearest_to_cell_centre(int i) const;
  /// Exact global closest point given an upper bound (a face evaluated at p).
  MeshPoint query(const Vec3& p, const detail::Candidate& start) const;
  /// Exact minimum over all faces within radius of p, with the tie rule; start must be one of them.
  void search(const Vec3& p, double radius, std::vector<detail::Candidate>& near) const;
  /// Tie rule over candidates (all faces within best + tie_tol must be present): chosen face and tie count.
  MeshPoint choose(const Vec3& p, const std::vector<detail::Candidate>& near) const;
  /// closest_near: closest() started from the previous result's face (see mesh_projector_near.cpp).
  MeshPoint coherent(const Vec3& p, const MeshPoint& previous) const;
  /// Turns the chosen candidate into a MeshPoint (normal, sign).
  MeshPoint finish(const Vec3& p, const detail::Candidate& c, int ties) const;
  Vec3 pseudo_normal(const detail::Candidate& c) const;
  double winding_number(const Vec3& p) const;
};

}  // namespace strata
