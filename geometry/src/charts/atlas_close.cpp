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
    std::optional<MeshChart> chart = ChartOrNone::make(corners, ChartDomain{});
    if (!chart) return false;
    const int id = static_cast<int>(a_.charts.size());
    a_.charts.push_back(std::move(*chart));
    a_.faces.push_back({f});
    a_.per_face[f].emplace_back(id, 0);  // the largest id: the list stays ascending
    work_.resize(id);  // work_ grows lazily (corners())
    work_.push_back(Work{std::move(corners), 1});
    if (!extend(id, g)) {  // cannot happen for two non-degenerate faces; undone to stay honest
      a_.per_face[f].pop_back();
      a_.faces.pop_back();
      a_.charts.pop_back();
      work_.pop_back();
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

  // Rebuilds every chart that took faces (scaled back into [0, 1]^2 if a face left it) with the
  // whole-chart check. It passes, since each face passed the same test against the others; if it
  // ever did not, the chart would lose the faces it took here rather than be kept unchecked.
  void finish() {
    for (int id = 0; id < static_cast<int>(work_.size()); ++id) {
      Work& w = work_[id];
      if (w.uv.empty() || w.uv.size() == w.faces) continue;
      fit_unit_square(w.uv);
      if (std::optional<MeshChart> c = ChartOrNone::make(std::move(w.uv), a_.charts[id].domain())) {
        a_.charts[id] = std::move(*c);
        continue;
      }
      while (a_.faces[id].size() > w.faces) leave(id, a_.faces[id].back());
    }
  }

  // Whether a chart was extended so that vertex v's whole fan lies in it: the charts holding most
  // of the fan (ties: the lower id; at most kFanCharts) are tried in turn, each taking the fan's
  // missing faces together. Only for a vertex inside the surface (every edge around it between
  // two faces, every face in some chart) whose fan is in no chart yet.
  bool close_fan(int v) {
    auto [first, last] = growth_.faces_around(v);
    std::vector<std::pair<int, int>> count;  // (-faces of the fan held, chart)
    for (const int* p = first; p != last; ++p) {
      if (a_.per_face[*p].empty()) return false;
      const auto& t = mesh_.faces[*p];
      for (int k = 0; k < 3; ++k)
        if ((t[k] == v || t[(k + 1) % 3] == v) && nb_[*p][k] < 0) return false;
      for (const auto& [id, l] : a_.per_face[*p]) {
        auto it = std::find_if(count.begin(), count.end(), [&](const auto& c) { return c.second == id; });
        if (it == count.end()) count.emplace_back(-1, id);
        else --it->first;
      }
    }
    std::sort(count.begin(), count.end());
    if (count.empty()) return false;
    if (-count[0].first == last - first) return false;  // whole already
    for (std::size_t i = 0; i < count.size() && i < kFanCharts; ++i) {
      const int id = count[i].second;
      std::vector<int> missing;
      for (const int* p = first; p != last; ++p)
        if (local(id, *p) < 0) missing.push_back(*p);
      if (extend(id, missing)) return true;
    }
    return false;
  }

 private:
  static constexpr std::size_t kFanCharts = 2;

  // A chart's corners while faces join it, and how many faces its MeshChart has.
  struct Work {
    std::vector<Tri> uv;  // empty until the chart is first extended
    std::size_t faces = 0;
  };

  std::vector<Tri>& corners(int id) {
    if (work_.size() < a_.charts.size()) work_.resize(a_.charts.size());
    Work& w = work_[id];
    if (w.uv.empty()) w.uv = a_.charts[id].corner_uv(), w.faces = w.uv.size();
    return w.uv;
  }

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

  // (u, v) of face h's corner opposite its edge `slot`, whose neighbour e lies in the chart (with
  // corners `uv`): h is unfolded about the edge into e's plane (on the far side from e's third
  // corner) and mapped by e's affine map, so the chart's map continues across the edge with e's
  // distortion.
  Vec2 unfolded(int id, const std::vector<Tri>& uv, int h, int slot) const {
    const auto& t = mesh_.faces[h];
    const int e = nb_[h][slot], le = local(id, e);
    const int a = t[slot], b = t[(slot + 1) % 3], p = t[(slot + 2) % 3];
    const auto& te = mesh_.faces[e];
    Vec2 ua = Vec2::Zero(), ub = Vec2::Zero(), uq = Vec2::Zero();
    int q = -1;
    for (int k = 0; k < 3; ++k) {
      if (te[k] == a) ua = uv[le][k];
      else if (te[k] == b) ub = uv[le][k];
      else q = te[k], uq = uv[le][k];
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

  // h's uv triangle if h can join chart `id` (corners `uv`) as a disk face: it meets the chart in
  // one edge with its third corner outside, or in two edges, and nowhere else (growth's rule), and
  // its placement (corners the chart has, the third unfolded as above) is not flipped.
  std::optional<Tri> placement(int id, const std::vector<Tri>& uv, int h) const {
    if (growth_.degenerate(h) || local(id, h) >= 0) return std::nullopt;
    const auto& t = mesh_.faces[h];
    int shared = 0, slot = -1;
    for (int k = 0; k < 3; ++k) {
      const int g = nb_[h][k];
      if (g >= 0 && local(id, g) >= 0) ++shared, slot = k;
      else if (edge_in(id, t[k], t[(k + 1) % 3])) return std::nullopt;  // contact through a non-manifold edge
    }
    if (shared != 1 && shared != 2) return std::nullopt;
    const int apex = shared == 1 ? (slot + 2) % 3 : -1;
    Tri tri;
    for (int k = 0; k < 3; ++k) {
      const auto [l, s] = corner_in(id, t[k]);
      if (k == apex) {
        if (l >= 0) return std::nullopt;  // the third corner touches the chart elsewhere: a pinch
        tri[k] = unfolded(id, uv, h, slot);
      } else {
        tri[k] = uv[l][s];
      }
    }
    // Flipped or (numerically, as MeshChart::check sees it) degenerate: refused at once.
    const double area = signed_area(tri) * a_.charts[id].orientation();
    const double longest = std::max({(tri[1] - tri[0]).norm(), (tri[2] - tri[1]).norm(), (tri[0] - tri[2]).norm()});
    if (!(area > 1e-14 * longest * longest)) return std::nullopt;
    return tri;
  }

  // Adds the faces `wanted` to chart `id`, each as placement() allows once the ones before it have
  // joined (in passes over the list), and keeps them only if all joined and none overlaps another
  // uv triangle (overlaps_from: linear in the chart's size, where checking the whole chart again
  // would cost a tree and all its pairs for each face); otherwise the chart is left as it was.
  // The chart itself is rebuilt, and checked as a whole, once at the end (finish()).
  bool extend(int id, const std::vector<int>& wanted) {
    std::vector<Tri>& uv = corners(id);
    const std::size_t before = uv.size();
    std::vector<int> joined;
    for (bool more = true; more && joined.size() < wanted.size();) {
      more = false;
      for (int h : wanted) {
        if (local(id, h) >= 0) continue;
        const std::optional<Tri> tri = placement(id, uv, h);
        if (!tri) continue;
        uv.push_back(*tri);
        join(id, h);  // so that the next faces see it (undone below if refused)
        joined.push_back(h);
        more = true;
      }
    }
    if (joined.size() == wanted.size() && !overlaps_from(uv, before)) return true;
    uv.resize(before);
    for (auto h = joined.rbegin(); h != joined.rend(); ++h) leave(id, *h);
    return false;
  }
  bool extend(int id, int h) { return extend(id, std::vector<int>{h}); }

  // h becomes chart id's next local face (its membership list stays ascending); leave undoes it.
  void join(int id, int h) {
    a_.faces[id].push_back(h);
    auto& members = a_.per_face[h];
    members.insert(std::lower_bound(members.begin(), members.end(), std::make_pair(id, 0)),
                   {id, static_cast<int>(a_.faces[id].size()) - 1});
  }
  void leave(int id, int h) {
    a_.faces[id].pop_back();
    auto& members = a_.per_face[h];
    members.erase(std::lower_bound(members.begin(), members.end(), std::make_pair(id, 0)));
  }

  const TriangleMesh& mesh_;
  const ChartGrowth& growth_;
  const std::vector<std::array<int, 3>>& nb_;
  AtlasParts a_;
  std::vector<Work> work_;  // per chart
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
  // Then each inner vertex's fan into one chart where that is cheap (the cover needs only the edges).
  for (int v = 0; v < static_cast<int>(mesh.vertices.size()); ++v) out.fans_closed += closer.close_fan(v);
  closer.finish();
  return out;
}

}  // namespace strata::detail
