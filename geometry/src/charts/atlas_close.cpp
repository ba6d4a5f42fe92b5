// Closing the atlas's cover across edges: every interior edge's two faces in one chart
// (docs/mesh-charts.md, "Atlas", "An open cover").
#include "atlas_close.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "disk_maps.hpp"

namespace strata::detail {

namespace {

using Tri = std::array<Vec2, 3>;

double signed_area(const Tri& t) {
  const Vec2 a = t[1] - t[0], b = t[2] - t[0];
  return 0.5 * (a.x() * b.y() - a.y() * b.x());
}

// Scales the corners uniformly into [0, 1]^2 (the longer side spanning it, as the conformal map
// does) if some corner left it; otherwise leaves them as they are, so that a chart keeps its
// (u, v) where a new face stays inside.
void fit_unit_square(std::vector<Tri>& corners) {
  Eigen::AlignedBox2d box;
  for (const Tri& t : corners)
    for (const Vec2& q : t) box.extend(q);
  if (box.min().minCoeff() >= 0 && box.max().maxCoeff() <= 1) return;
  const double span = box.sizes().maxCoeff();
  for (Tri& t : corners)
    for (Vec2& q : t) q = (q - box.min()) / span;
}

class Closer {
 public:
  Closer(const TriangleMesh& mesh, const ChartGrowth& growth, AtlasParts atlas)
      : mesh_(mesh), growth_(growth), nb_(growth.neighbours()), a_(atlas) {}

  // Local index of `face` in chart `id`, or -1.
  int local(int id, int face) const {
    for (const auto& [c, l] : a_.per_face[face])
      if (c == id) return l;
    return -1;
  }

  bool share_chart(int f, int g) const {
    for (const auto& [c, l] : a_.per_face[f])
      if (local(c, g) >= 0) return true;
    return false;
  }

  // Whether some chart of f can take g (the face across one of f's edges) as one more face.
  bool take(int f, int g) {
    const std::vector<std::pair<int, int>> charts = a_.per_face[f];  // extend() changes g's list only
    for (const auto& [id, l] : charts)
      if (extend(id, g)) return true;
    return false;
  }

  // A new chart holding the edge between f and g: f laid out isometrically, then g and the faces
  // around the edge's two ends added as extend() allows (each continuing its neighbour's map, so
  // the chart is the development of the edge's neighbourhood, as far as it does not overlap).
  bool new_chart(int f, int g) {
    const auto& t = mesh_.faces[f];
    const Vec3 &a = mesh_.vertices[t[0]], &b = mesh_.vertices[t[1]], &c = mesh_.vertices[t[2]];
    const Vec3 x = (b - a).normalized(), n = (b - a).cross(c - a);
    const Vec3 y = n.cross(x).normalized();
    std::vector<Tri> corners{Tri{Vec2(0, 0), Vec2((b - a).norm(), 0), Vec2((c - a).dot(x), (c - a).dot(y))}};
    fit_unit_square(corners);
    std::optional<MeshChart> chart = ChartOrNone::make(std::move(corners), ChartDomain{});
    if (!chart) return false;
    const int id = static_cast<int>(a_.charts.size());
    a_.charts.push_back(std::move(*chart));
    a_.faces.push_back({f});
    a_.per_face[f].emplace_back(id, 0);  // the largest id: the list stays ascending
    if (!extend(id, g)) {  // cannot happen for two non-degenerate faces; undone to stay honest
      a_.per_face[f].pop_back();
      a_.faces.pop_back();
      a_.charts.pop_back();
      return false;
    }
    // The rest of the two ends' fans, each face once it meets the chart in an edge (a fan is
    // small: passes until nothing more fits).
    for (bool more = true; more;) {
      more = false;
      for (int v : t) {
        if (std::find(mesh_.faces[g].begin(), mesh_.faces[g].end(), v) == mesh_.faces[g].end()) continue;  // off the edge
        auto [first, last] = growth_.faces_around(v);
        for (const int* p = first; p != last; ++p)
          if (local(id, *p) < 0 && touches_chart_edge(id, *p) && extend(id, *p)) more = true;
      }
    }
    return true;
  }

 private:
  bool touches_chart_edge(int id, int h) const {
    for (int g : nb_[h])
      if (g >= 0 && local(id, g) >= 0) return true;
    return false;
  }

  // A face of chart `id` around vertex v: (local face, corner slot), or (-1, -1).
  std::pair<int, int> corner_in(int id, int v) const {
    auto [first, last] = growth_.faces_around(v);
    for (const int* p = first; p != last; ++p) {
      const int l = local(id, *p);
      if (l < 0) continue;
      for (int k = 0; k < 3; ++k)
        if (mesh_.faces[*p][k] == v) return {l, k};
    }
    return {-1, -1};
  }

  // Whether some face of chart `id` has the edge (a, b).
  bool edge_in(int id, int a, int b) const {
    auto [first, last] = growth_.faces_around(a);
    for (const int* p = first; p != last; ++p) {
      const auto& t = mesh_.faces[*p];
      if ((t[0] == b || t[1] == b || t[2] == b) && local(id, *p) >= 0) return true;
    }
    return false;
  }

  // (u, v) of face h's corner opposite its edge `slot`, whose neighbour e lies in chart `id`: h is
  // unfolded about the edge into e's plane (on the far side from e's third corner) and mapped by
  // e's affine map, so the chart's map continues across the edge with e's distortion.
  Vec2 unfolded(int id, int h, int slot) const {
    const auto& t = mesh_.faces[h];
    const int e = nb_[h][slot], le = local(id, e);
    const int a = t[slot], b = t[(slot + 1) % 3], p = t[(slot + 2) % 3];
    const auto& te = mesh_.faces[e];
    const auto& uv = a_.charts[id].corner_uv()[le];
    Vec2 ua, ub, uq;
    int q = -1;
    for (int k = 0; k < 3; ++k) {
      if (te[k] == a) ua = uv[k];
      else if (te[k] == b) ub = uv[k];
      else q = te[k], uq = uv[k];
    }
    const auto& X = mesh_.vertices;
    const Vec3 d = X[b] - X[a];
    const double len2 = d.squaredNorm();
    const double s = (X[p] - X[a]).dot(d) / len2, r = (X[p] - X[a] - s * d).norm();
    const double g = (X[q] - X[a]).dot(d) / len2, qn = (X[q] - X[a] - g * d).norm();
    // Unfolded p - a = s d - (r / qn) (q - a - g d) = alpha d + beta (q - a).
    const double beta = -r / qn, alpha = s - beta * g;
    return ua + alpha * (ub - ua) + beta * (uq - ua);
  }

  // Adds face h to chart `id` if the chart stays a topological disk (h meets it in one edge with
  // its third corner outside, or in two edges, and nowhere else: growth's rule) and its map stays
  // bijective with h's corners placed as above (the chart is checked again as a whole).
  bool extend(int id, int h) {
    if (growth_.degenerate(h) || local(id, h) >= 0) return false;
    const auto& t = mesh_.faces[h];
    int shared = 0, slot = -1;
    for (int k = 0; k < 3; ++k) {
      const int g = nb_[h][k];
      if (g >= 0 && local(id, g) >= 0) ++shared, slot = k;
      else if (edge_in(id, t[k], t[(k + 1) % 3])) return false;  // contact through a non-manifold edge
    }
    if (shared != 1 && shared != 2) return false;
    const MeshChart& chart = a_.charts[id];
    const int apex = shared == 1 ? (slot + 2) % 3 : -1;
    Tri tri;
    for (int k = 0; k < 3; ++k) {
      const auto [l, s] = corner_in(id, t[k]);
      if (k == apex) {
        if (l >= 0) return false;  // the third corner touches the chart elsewhere: a pinch
        tri[k] = unfolded(id, h, slot);
      } else {
        tri[k] = chart.corner_uv()[l][s];
      }
    }
    const double area = signed_area(tri) * chart.orientation();
    if (!(area > 0)) return false;  // flipped or degenerate: no need to check the whole chart
    std::vector<Tri> corners = chart.corner_uv();
    corners.push_back(tri);
    fit_unit_square(corners);
    std::optional<MeshChart> grown = ChartOrNone::make(std::move(corners), chart.domain());
    if (!grown) return false;
    a_.charts[id] = std::move(*grown);
    a_.faces[id].push_back(h);
    auto& members = a_.per_face[h];
    const auto at = std::lower_bound(members.begin(), members.end(), std::make_pair(id, 0));
    members.insert(at, {id, static_cast<int>(a_.faces[id].size()) - 1});
    return true;
  }

  const TriangleMesh& mesh_;
  const ChartGrowth& growth_;
  const std::vector<std::array<int, 3>>& nb_;
  AtlasParts a_;
};

}  // namespace

CoverRepairs close_cover(const TriangleMesh& mesh, const ChartGrowth& growth, AtlasParts atlas) {
  Closer closer(mesh, growth, atlas);
  const std::vector<std::array<int, 3>>& nb = growth.neighbours();
  CoverRepairs out;
  for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f)
    for (int g : nb[f]) {
      // Each edge once; faces in no chart (degenerate, or of a failed chart) are left as they are.
      if (g <= f || atlas.per_face[f].empty() || atlas.per_face[g].empty() || closer.share_chart(f, g)) continue;
      if (closer.take(f, g) || closer.take(g, f)) ++out.faces_added;
      else if (closer.new_chart(f, g)) ++out.charts_added;
    }
  return out;
}

}  // namespace strata::detail
