// validate_mesh on hand-made defects and on CGAL's real meshes. Combinatorial counts are
// re-derived here from the face list with independent, deliberately simple code.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"

using namespace strata;

namespace {

struct Reference {
  std::size_t border = 0, non_manifold_edges = 0, edges = 0, vertices = 0, components = 0;
};

// Edge incidences with a std::map and components by repeated flooding over shared edges.
Reference reference_counts(const TriangleMesh& m) {
  Reference r;
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  std::set<int> used;
  for (int f = 0; f < static_cast<int>(m.faces.size()); ++f)
    for (int k = 0; k < 3; ++k) {
      int a = m.faces[f][k], b = m.faces[f][(k + 1) % 3];
      used.insert(a);
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  r.vertices = used.size();
  r.edges = edge_faces.size();
  std::vector<std::vector<int>> adj(m.faces.size());
  for (const auto& [e, fs] : edge_faces) {
    if (fs.size() == 1) ++r.border;
    if (fs.size() > 2) ++r.non_manifold_edges;
    for (int f : fs)
      for (int g : fs)
        if (f != g) adj[f].push_back(g);
  }
  std::vector<int> seen(m.faces.size(), 0);
  for (std::size_t s = 0; s < m.faces.size(); ++s) {
    if (seen[s]) continue;
    ++r.components;
    std::vector<int> todo{static_cast<int>(s)};
    seen[s] = 1;
    while (!todo.empty()) {
      const int f = todo.back();
      todo.pop_back();
      for (int g : adj[f])
        if (!seen[g]) seen[g] = 1, todo.push_back(g);
    }
  }
  return r;
}

TriangleMesh tetra(const Vec3& shift = Vec3::Zero()) {
  TriangleMesh m;
  m.vertices = {shift + Vec3(0, 0, 0), shift + Vec3(1, 0, 0), shift + Vec3(0, 1, 0), shift + Vec3(0, 0, 1)};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

void append(TriangleMesh& m, const TriangleMesh& other) {
  const int n = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (auto f : other.faces) m.faces.push_back({f[0] + n, f[1] + n, f[2] + n});
}

}  // namespace

TEST(MeshValidate, CleanTetrahedron) {
  const MeshReport r = validate_mesh(tetra());
  EXPECT_TRUE(r.clean()) << r.summary();
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.summary(), "4 triangles, 4 vertices, closed, manifold, genus 0, 1 component");
}

TEST(MeshValidate, FindsEachDefect) {
  {  // open: one face removed -> 3 border edges
    TriangleMesh m = tetra();
    m.faces.pop_back();
    const MeshReport r = validate_mesh(m);
    EXPECT_EQ(r.border_edges, 3u);
    EXPECT_EQ(r.genus, -1);
    EXPECT_FALSE(r.clean());
  }
  {  // non-manifold edge: a third triangle on edge (0, 1)
    TriangleMesh m = tetra();
    m.vertices.push_back(Vec3(0.5, -1, 0.3));
    m.faces.push_back({0, 1, 4});
    const MeshReport r = validate_mesh(m);
    EXPECT_EQ(r.non_manifold_edges, 1u);
    EXPECT_FALSE(r.manifold());
  }
  {  // non-manifold vertex: two tetrahedra sharing only vertex 0
    TriangleMesh m = tetra();
    TriangleMesh t2 = tetra();
    for (auto& v : t2.vertices) v = -v;
    for (auto& f : t2.faces) std::swap(f[1], f[2]);  // keep outward orientation after the point reflection
    append(m, t2);
    for (auto& f : m.faces)
      for (auto& v : f)
        if (v == 4) v = 0;  // weld the two apexes
    const MeshReport r = validate_mesh(m);
    EXPECT_EQ(r.non_manifold_vertices, 1u) << r.summary();
    EXPECT_EQ(r.non_manifold_edges, 0u);
    EXPECT_EQ(r.border_edges, 0u);
  }
  {  // degenerate: collinear triangle added (makes the mesh open too)
    TriangleMesh m = tetra();
    m.vertices.push_back(Vec3(2, 0, 0));
    m.faces.push_back({0, 1, 4});
    EXPECT_EQ(validate_mesh(m).degenerate_faces, 1u);
  }
  {  // misoriented: one face flipped
    TriangleMesh m = tetra();
    std::swap(m.faces[3][1], m.faces[3][2]);
    const MeshReport r = validate_mesh(m);
    EXPECT_EQ(r.misoriented_edges, 3u);
    EXPECT_FALSE(r.clean());
  }
  {  // self-intersection: two crossing tetrahedra, two components
    TriangleMesh m = tetra();
    append(m, tetra(Vec3(0.2, 0.2, 0.2)));
    const MeshReport r = validate_mesh(m);
    EXPECT_GT(r.self_intersecting_pairs, 0u);
    EXPECT_EQ(r.components, 2u);
    EXPECT_FALSE(r.clean());
  }
  {  // disjoint tetrahedra: clean, 2 components, total genus 0
    TriangleMesh m = tetra();
    append(m, tetra(Vec3(5, 0, 0)));
    const MeshReport r = validate_mesh(m);
    EXPECT_TRUE(r.clean());
    EXPECT_EQ(r.components, 2u);
    EXPECT_EQ(r.genus, 0);
  }
}

TEST(MeshValidate, RejectsEmptyAndOutOfRange) {
  EXPECT_THROW(validate_mesh(TriangleMesh{}), Error);
  TriangleMesh m = tetra();
  m.faces.push_back({0, 1, 9});
  EXPECT_THROW(validate_mesh(m), Error);
}

// What validation reports for CGAL's data set (verified by hand on CGAL 5.5's data.tar.gz):
// border/edge/component counts re-derived independently, genus from V - E + F.
TEST(MeshValidate, RealMeshes) {
  struct Expect {
    const char* name;
    std::size_t faces, border;
    int genus;
    std::size_t self_pairs;
  };
  const Expect cases[] = {
      {"elephant.off", 5558, 0, 3, 0},  {"mushroom.off", 4608, 64, -1, 0}, {"knot1.off", 6400, 0, 1, 0},
      {"armadillo.off", 52000, 0, 0, 0}, {"bunny00.off", 75408, 0, 0, 0},   {"fandisk.off", 12946, 0, 0, 0},
      {"camel.off", 19536, 0, 0, 20},    {"cow.off", 5804, 0, 0, 101},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const TriangleMesh m = load_mesh(std::string(STRATA_MESH_DIR) + "/" + c.name);
    const MeshReport r = validate_mesh(m);
    const Reference ref = reference_counts(m);
    EXPECT_EQ(r.faces, c.faces);
    EXPECT_EQ(r.border_edges, c.border);
    EXPECT_EQ(r.border_edges, ref.border);
    EXPECT_EQ(r.non_manifold_edges, ref.non_manifold_edges);
    EXPECT_EQ(r.non_manifold_edges, 0u);
    EXPECT_EQ(r.non_manifold_vertices, 0u);
    EXPECT_EQ(r.vertices, ref.vertices);
    EXPECT_EQ(r.components, 1u);
    EXPECT_EQ(r.components, ref.components);
    EXPECT_EQ(r.degenerate_faces, 0u);
    EXPECT_EQ(r.self_intersecting_pairs, c.self_pairs);
    EXPECT_EQ(r.genus, c.genus) << r.summary();
    if (ref.border == 0) {
      const long long chi = static_cast<long long>(ref.vertices) - ref.edges + m.faces.size();
      EXPECT_EQ(2 - chi, 2 * c.genus);
    }
    EXPECT_EQ(r.clean(), c.border == 0 && c.self_pairs == 0) << r.summary();
  }
}
