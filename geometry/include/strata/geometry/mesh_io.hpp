#pragma once
// Reading triangle meshes (CGAL IO) and saying what is wrong with them.
#include <cstddef>
#include <string>
#include <vector>

#include "strata/geometry/mesh.hpp"

namespace strata {

/// Reads OFF, OBJ (with its vt texture coordinates, if any), PLY or STL, chosen by extension.
/// Quads and n-gons are triangulated (CGAL's triangulate_face; texture coordinates follow their
/// corners) and counted in TriangleMesh::triangulated_polygons. Throws strata::Error if the file
/// is missing, unreadable, malformed, empty, declares more elements than it can hold, has a
/// coordinate that is not finite or above kMaxCoordinate, an index out of range, or a polygon
/// that cannot be triangulated (the message names the face).
TriangleMesh load_mesh(const std::string& path);

/// What validation found in a mesh. Counts are exact (CGAL predicates).
struct MeshReport {
  std::size_t vertices = 0, faces = 0;
  std::size_t degenerate_faces = 0;       ///< zero-area (collinear) triangles
  std::size_t border_edges = 0;           ///< edges with one incident face (open mesh)
  std::size_t non_manifold_edges = 0;     ///< edges with more than two incident faces
  std::size_t non_manifold_vertices = 0;  ///< vertices whose faces form more than one fan
  std::size_t self_intersecting_pairs = 0;///< pairs of faces that intersect other than at shared features
  std::vector<int> self_intersecting_faces;///< the faces of those pairs, sorted, each once
  std::size_t misoriented_edges = 0;      ///< manifold edges traversed in the same direction by both faces
  std::size_t components = 0;             ///< connected components (through edges)
  std::size_t triangulated_polygons = 0;  ///< quads and n-gons of the file split into these triangles on load
  int genus = -1;                         ///< from Euler characteristic (sum over components), -1 unless closed, manifold, oriented
  bool closed() const { return border_edges == 0; }
  bool manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
  bool self_intersecting() const { return self_intersecting_pairs > 0; }
  /// Closed, manifold, consistently oriented, no degenerate face, no self-intersection: the exact side test applies.
  bool clean() const {
    return closed() && manifold() && misoriented_edges == 0 && degenerate_faces == 0 && !self_intersecting();
  }
  /// One line: "52000 triangles, 26002 vertices, closed, manifold, genus 0, 1 component".
  std::string summary() const;
};

/// Validates a mesh; throws only if it has no faces, an index is out of range, or a vertex
/// coordinate is not finite or above kMaxCoordinate in magnitude.
MeshReport validate_mesh(const TriangleMesh& mesh);

}  // namespace strata
