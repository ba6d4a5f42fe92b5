// MeshAtlas: grown charts (atlas_grow.cpp), each parameterised onto a disk, and the lookups
// between global faces and chart-local ones.
#include "strata/geometry/mesh_atlas.hpp"
#include "strata/geometry/object.hpp"

#include <tbb/task_group.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <deque>
#include <limits>
#include <optional>

#include "atlas_close.hpp"
#include "atlas_grow.hpp"
#include "disk_maps.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"

namespace strata {

namespace {

// The chart's faces as a mesh of their own (vertices renumbered in order of first use). The
// global -> local vertex numbers are kept in a per-thread array over the mesh's vertices (reset
// through the chart's own vertices afterwards) rather than a hash map.
TriangleMesh submesh(const TriangleMesh& mesh, const std::vector<int>& faces) {
  thread_local std::vector<int> local;
  if (local.size() < mesh.vertices.size()) local.assign(mesh.vertices.size(), -1);
  TriangleMesh out;
  out.faces.reserve(faces.size());
  std::vector<int> global;  // local -> global vertex
  struct Reset {            // leaves `local` all -1 however this returns (a throw included)
    std::vector<int>& local;
    const std::vector<int>& global;
    ~Reset() {
      for (int v : global) local[v] = -1;
    }
  } reset{local, global};
  for (int f : faces) {
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces[f][k];
      if (local[v] < 0) {
        local[v] = static_cast<int>(global.size());
        global.push_back(v);
        out.vertices.push_back(mesh.vertices[v]);
      }
      t[k] = local[v];
    }
    out.faces.push_back(t);
  }
  return out;
}

// A parameterised chart and the grown chart it maps.
struct Built {
  detail::GrownChart grown;
  std::optional<MeshChart> chart;
};

std::optional<MeshChart> as_chart(ChartAttempt a) {
  if (!a.ok) return std::nullopt;
  if (a.chart) return std::move(a.chart);  // already built and checked by the attempt
  return detail::ChartOrNone::make(std::move(a.corner_uv), a.domain);  // the reason of a refusal is not kept
}

// Radii tried for a conformal map, as fractions of the chart radius: a smaller chart is flatter
// and its border simpler, so the free-border map folds less often.
constexpr double kConformalScales[] = {1.0, 0.6, 0.36};

// The chart grown from `first`'s seed, parameterised: the least-squares conformal map (low
// angle distortion, free border) of the first of kConformalScales whose map is bijective in
// double precision; else the fixed-border mean-value map of the full chart (bijective by
// construction, more distorted near a jagged border).
Built parameterise(const TriangleMesh& mesh, const detail::ChartGrowth& growth, detail::GrownChart first) {
  for (double scale : kConformalScales) {
    detail::GrownChart g = scale == 1.0 ? first : growth.grow(first.seed, scale);
    if (auto chart = as_chart(conformal_disk_chart(submesh(mesh, g.faces))))
      return Built{std::move(g), std::move(chart)};
  }
  MeshReport disk;  // what growth guarantees: one manifold component without degenerate faces
  disk.components = 1;
  auto chart = as_chart(parameterization_chart(submesh(mesh, first.faces), disk));
  return Built{std::move(first), std::move(chart)};
}

// Rounds of growth: a smaller conformal chart can leave faces of its first growth in no chart;
// the next round covers them, until none is left (or rounds run out: reported as uncovered).
constexpr int kCoverRounds = 4;

}  // namespace

struct MeshAtlas::Impl {
  std::vector<MeshChart> charts;
  std::vector<std::vector<int>> faces;          // per chart: local face -> global face
  std::vector<int> member_start;                // CSR per global face: (chart, local face) pairs
  std::vector<std::pair<int, int>> members;
  std::vector<int> home;
  AtlasStats stats;

  int local_face(int id, int face) const {
    for (int m = member_start[face]; m < member_start[face + 1]; ++m)
      if (members[m].first == id) return members[m].second;
    return -1;
  }
};

MeshAtlas::MeshAtlas(const TriangleMesh& mesh, const AtlasOptions& options, const std::string& label)
    : impl_(std::make_unique<Impl>()) {
  require(!mesh.faces.empty(), label + ": cannot build an atlas of an empty mesh");
  require(options.cone_degrees > 0 && options.cone_degrees < 180 && options.radius > 0 &&
              options.core_fraction > 0 && options.core_fraction <= 1,
          label + ": atlas options must have 0 < cone < 180 degrees, radius > 0 and 0 < core fraction <= 1");
  Impl& m = *impl_;
  const std::size_t nf = mesh.faces.size();
  const detail::ChartGrowth growth(mesh, options);
  std::vector<std::vector<std::pair<int, int>>> per_face(nf);
  std::vector<double> home_rank(nf, std::numeric_limits<double>::infinity());
  m.home.assign(nf, -1);
  std::vector<char> todo(nf, 1);
  for (int round = 0; round < kCoverRounds; ++round) {
    // Each chart is mapped on another thread while the next seed is found and its chart grown
    // (seeding is sequential); the charts are then taken in seeding order, as they were grown.
    std::deque<Built> built;  // grows at the back without moving the slots the tasks fill
    tbb::task_group mapping;
    const std::size_t grown = growth.cover(todo, [&](detail::GrownChart g) {
      Built& slot = built.emplace_back();
      slot.grown = std::move(g);  // parameterise takes it from there
      mapping.run([&mesh, &growth, &slot] { slot = parameterise(mesh, growth, std::move(slot.grown)); });
    });
    mapping.wait();
    if (grown == 0) break;
    for (Built& b : built) {
      if (!b.chart) {
        ++m.stats.failed_charts;
        continue;
      }
      const int id = static_cast<int>(m.charts.size());
      m.charts.push_back(std::move(*b.chart));
      m.faces.push_back(b.grown.faces);
      for (std::size_t local = 0; local < b.grown.faces.size(); ++local) {
        const int f = b.grown.faces[local];
        per_face[f].emplace_back(id, static_cast<int>(local));
        // Home: a core membership beats any other; then the nearest seed; then the lower id.
        const double rank = b.grown.distance[local] + (b.grown.core[local] ? 0.0 : 1e300);
        if (rank < home_rank[f]) home_rank[f] = rank, m.home[f] = id;
      }
    }
    bool left = false;
    for (std::size_t f = 0; f < nf; ++f) {
      todo[f] = per_face[f].empty() && !growth.degenerate(static_cast<int>(f));
      left = left || todo[f];
    }
    if (!left) break;
  }
  // Growth leaves some interior edges with their two faces in no common chart (both charts'
  // borders run along them); charts are extended across them, or small ones added, so that the
  // atlas is an open cover across every edge. Homes stay: the new memberships are no core.
  const detail::CoverRepairs repairs = detail::close_cover(mesh, growth, {m.charts, m.faces, per_face});
  m.stats.cover_faces_added = repairs.faces_added;
  m.stats.cover_charts_added = repairs.charts_added;
  m.stats.cover_fans_closed = repairs.fans_closed;
  m.member_start.assign(nf + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    m.member_start[f + 1] = m.member_start[f] + static_cast<int>(per_face[f].size());
    m.members.insert(m.members.end(), per_face[f].begin(), per_face[f].end());
    if (per_face[f].empty()) ++m.stats.uncovered_faces;
  }
  m.stats.charts = m.charts.size();
  m.stats.mean_charts_per_face = static_cast<double>(m.members.size()) / static_cast<double>(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = mesh.faces[f];
    const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    if (n.norm() == 0) ++m.stats.degenerate_faces;
  }
}

MeshAtlas::~MeshAtlas() = default;
MeshAtlas::MeshAtlas(MeshAtlas&&) noexcept = default;
MeshAtlas& MeshAtlas::operator=(MeshAtlas&&) noexcept = default;

int MeshAtlas::size() const { return static_cast<int>(impl_->charts.size()); }

// The messages are built only on failure: uv and locate are on every projection's path.
const MeshChart& MeshAtlas::chart(int id) const {
  if (id < 0 || id >= size())
    throw Error("chart " + std::to_string(id) + " does not exist; the atlas's chart ids are 0 to " +
                std::to_string(size() - 1));
  return impl_->charts[id];
}

int MeshAtlas::global_face(int id, int local) const {
  chart(id);
  require(local >= 0 && local < static_cast<int>(impl_->faces[id].size()),
          "chart " + std::to_string(id) + " has no local face " + std::to_string(local));
  return impl_->faces[id][local];
}

std::vector<int> MeshAtlas::charts_of(int face) const {
  require(face >= 0 && face < static_cast<int>(impl_->home.size()), "face " + std::to_string(face) + " does not exist");
  std::vector<int> out;
  for (int m = impl_->member_start[face]; m < impl_->member_start[face + 1]; ++m) out.push_back(impl_->members[m].first);
  return out;
}

int MeshAtlas::home_chart(int face) const {
  if (face < 0 || face >= static_cast<int>(impl_->home.size()))
    throw Error("face " + std::to_string(face) + " does not exist");
  return impl_->home[face];
}

Vec2 MeshAtlas::uv(int id, int face, const Vec3& barycentric) const {
  const MeshChart& c = chart(id);
  const int local = face >= 0 && face < static_cast<int>(impl_->home.size()) ? impl_->local_face(id, face) : -1;
  if (local < 0) throw Error("face " + std::to_string(face) + " is not in chart " + std::to_string(id));
  return c.uv(local, barycentric);
}

AtlasLocation MeshAtlas::locate(int id, double u, double v) const {
  const ChartLocation l = chart(id).locate(u, v);
  return AtlasLocation{impl_->faces[id][l.face], l.barycentric, l.uv_distance};
}

SurfaceCoords MeshAtlas::convert(const SurfaceCoords& coords, int to) const {
  chart(to);  // a bad id is refused before any work
  const AtlasLocation l = locate(coords.chart, coords.u, coords.v);
  if (l.uv_distance > kChartImageTolerance)  // locate clamped it: no surface point to convert
    throw Error(outside_chart_image(coords));
  const int local = impl_->local_face(to, l.face);
  if (local < 0)
    throw Error("the point " + uv_text(coords) + " of chart " + std::to_string(coords.chart) + " is not in chart " +
                std::to_string(to));
  const Vec2 uv = impl_->charts[to].uv(local, l.barycentric);
  return SurfaceCoords{uv.x(), uv.y(), coords.z, to};
}

const AtlasStats& MeshAtlas::stats() const { return impl_->stats; }

}  // namespace strata
