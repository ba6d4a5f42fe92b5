// MeshObject: MeshProjector (closest mode) + MeshChart + SmoothShell (smooth mode) as a strata::Object.
#include "strata/geometry/mesh_object.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <exception>
#include <mutex>
#include <optional>
#include <sstream>

#include <tbb/collaborative_call_once.h>
#include <tbb/parallel_invoke.h>

#include "internal/edge_sides.hpp"
#include "internal/projector_cache.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_atlas.hpp"
#include "strata/geometry/mesh_projector.hpp"
#include "strata/geometry/smooth_shell.hpp"

namespace strata {

namespace {

TriangleMesh transformed(TriangleMesh mesh, const MeshObjectOptions& o, const std::string& label, Vec3& offset) {
  require(std::isfinite(o.scale) && o.scale > 0,
          label + ": scale must be a positive finite number, got " + std::to_string(o.scale));
  offset = Vec3::Zero();
  if (o.recenter && !mesh.vertices.empty()) {
    Box3 box;
    for (const Vec3& p : mesh.vertices) {
      box.lo = box.lo.cwiseMin(p);
      box.hi = box.hi.cwiseMax(p);
    }
    offset = box.center();
  }
  if (o.recenter || o.scale != 1)
    for (Vec3& p : mesh.vertices) p = o.scale * (p - offset);
  return mesh;
}

// Closest-mode reach (see the header): an edge is convex or reflex if the far vertex of one
// face lies clearly below or above the plane of the other.
Reach closest_reach(const TriangleMesh& mesh, double diagonal) {
  const std::vector<detail::EdgeSide> sides = detail::sorted_edge_sides(mesh.faces);
  const double tol = 1e-12 * diagonal;
  bool convex = false, reflex = false;
  detail::for_each_edge(sides, [&](std::size_t i, std::size_t j) {
    if (j - i == 1) return true;
    if (j - i > 2) {  // non-manifold edge: both kinds of overlap are possible
      convex = reflex = true;
      return false;
    }
    const auto& t = mesh.faces[sides[i].face];
    const Vec3 a = mesh.vertices[t[0]];
    const Vec3 n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    if (n.norm() == 0) return true;
    const auto& other = sides[i + 1];
    const double h = n.normalized().dot(mesh.vertices[mesh.faces[other.face][(other.slot + 2) % 3]] - a);
    if (h < -tol) convex = true;
    if (h > tol) reflex = true;
    return !(convex && reflex);
  });
  const double inf = std::numeric_limits<double>::infinity();
  return Reach{convex ? 0.0 : inf, reflex ? 0.0 : inf};
}

// The projector and the chart need only the validated mesh, and each other not at all: they are
// built side by side (armadillo, 52k faces: the disk parameterisation's serial sparse solve runs
// while the projector's tree is built). Their errors are raised in the order of a serial build.
// With a cache folder, a projector built for the same mesh by an earlier run is read back instead
// of validating and building (its report included); a newly built one is stored for the next run.
MeshProjector build_projector_and_chart(TriangleMesh mesh, const MeshObjectOptions& o, const std::string& label,
                                        ChartChoice& choice) {
  std::optional<MeshProjector> projector = detail::ProjectorCache::load(o.chart_cache, mesh);
  const bool cached = projector.has_value();
  // Validation throws for an empty mesh or bad indices (a cached mesh has neither).
  MeshReport report = cached ? projector->report() : validate_mesh(mesh);
  std::exception_ptr projector_failed, chart_failed;
  tbb::parallel_invoke(
      [&] {
        if (cached) return;
        try {
          projector.emplace(mesh, report);
          detail::ProjectorCache::store(o.chart_cache, *projector);
        } catch (...) {
          projector_failed = std::current_exception();
        }
      },
      [&] {
        try {
          choice = choose_chart(mesh, report, o.chart, label, o.chart_cache);
        } catch (...) {
          chart_failed = std::current_exception();
        }
      });
  if (projector_failed) std::rethrow_exception(projector_failed);
  if (chart_failed) std::rethrow_exception(chart_failed);
  return std::move(*projector);
}

}  // namespace

struct MeshObject::Impl {
  std::string label;
  Vec3 offset = Vec3::Zero();
  ChartChoice choice;
  MeshProjector projector;
  // Only reach() needs it (planning, not projecting): computed on first use.
  mutable Reach closest_reach;
  mutable std::once_flag reach_once;
  // Collaborative: the shell is built in parallel (its per-face thickness), usually on the first
  // lift inside someone's parallel loop (the planner's candidate sampling, `strata lift`'s
  // chunks). With std::call_once the other threads blocked on the flag and the build ran on one
  // thread (perf on bunny00's plan: every hull test on one thread); here they help build it.
  mutable tbb::collaborative_once_flag shell_once;
  mutable std::unique_ptr<SmoothShell> shell;

  Impl(TriangleMesh mesh, const std::string& name, const MeshObjectOptions& o)
      : label(name), projector(build_projector_and_chart(transformed(std::move(mesh), o, name, offset), o, name, choice)) {}

  bool has_chart() const { return choice.chart || choice.atlas; }
  void require_chart() const {
    if (!has_chart()) throw Error(choice.reason);
  }

  // (chart, u, v) of a face point: the one chart's, or the atlas's home chart of the face.
  bool chart_uv(int face, const Vec3& b, SurfaceCoords& c) const {
    if (choice.chart) {
      const Vec2 uv = choice.chart->uv(face, b);
      c.u = uv.x(), c.v = uv.y(), c.chart = 0;
      return true;
    }
    if (!choice.atlas) return false;
    const int home = choice.atlas->home_chart(face);
    if (home < 0) return false;  // a degenerate face, in no chart
    const Vec2 uv = choice.atlas->uv(home, face, b);
    c.u = uv.x(), c.v = uv.y(), c.chart = home;
    return true;
  }

  const MeshChart& chart_of(int id) const {
    require_chart();
    return choice.chart ? *choice.chart : choice.atlas->chart(id);
  }

  // coords checked (the mesh has a chart, the id exists, (u, v) lies in its domain) and normalised.
  SurfaceCoords normalized(const Object& self, const SurfaceCoords& coords) const {
    require_chart();
    check_chart_id(self, coords.chart);
    return normalize_coords(chart_of(coords.chart).domain(), coords);
  }

  // Face and barycentric coordinates of (u, v) in chart c.chart (c from normalized()).
  ChartLocation locate(const SurfaceCoords& c) const {
    if (choice.chart) return choice.chart->locate(c.u, c.v);
    const AtlasLocation l = choice.atlas->locate(c.chart, c.u, c.v);
    return ChartLocation{l.face, l.barycentric, l.uv_distance};
  }

  // locate(), refusing (u, v) that the chart's triangles do not cover (which locate clamps).
  ChartLocation locate_in_image(const SurfaceCoords& c) const {
    const ChartLocation l = locate(c);
    if (l.uv_distance > kChartImageTolerance)
      throw Error(label + ": " + outside_chart_image(c));
    return l;
  }

  Projection from_closest(const MeshPoint& m) const {
    Projection r;
    r.coords.z = m.signed_distance;
    r.point = m.point;
    r.normal = m.normal;
    r.face = m.face;
    r.barycentric = m.barycentric;
    r.ties = m.ties;
    r.has_uv = chart_uv(m.face, m.barycentric, r.coords);
    return r;
  }

  Projection from_shell(const SmoothShell::Point& s) const {
    const Lifted l = shell->lift(s.face, s.barycentric, s.z);
    Projection r;
    r.coords.z = s.z;
    r.has_uv = chart_uv(s.face, s.barycentric, r.coords);
    r.point = l.surface_point;
    r.normal = l.normal;
    r.face = s.face;
    r.barycentric = s.barycentric;
    return r;
  }
};

MeshObject::MeshObject(const std::string& path, const MeshObjectOptions& options)
    : MeshObject(load_mesh(path), std::filesystem::path(path).filename().string(), options) {}

MeshObject::MeshObject(TriangleMesh mesh, const std::string& label, const MeshObjectOptions& options)
    : impl_(std::make_unique<Impl>(std::move(mesh), label, options)) {}

MeshObject::~MeshObject() = default;

std::string MeshObject::name() const {
  std::ostringstream s;
  s << "mesh " << impl_->label << " (" << impl_->projector.mesh().faces.size() << " triangles, ";
  if (const std::size_t n = impl_->projector.report().triangulated_polygons; n > 0)
    s << n << " polygons triangulated on load, ";
  if (impl_->choice.atlas) s << "atlas of " << impl_->choice.atlas->size() << " charts)";
  else s << (impl_->choice.chart ? std::string("chart ") + chart_source_name(impl_->choice.source) : "no chart") << ")";
  return s.str();
}

Box3 MeshObject::bounds() const { return impl_->projector.bounds(); }
bool MeshObject::has_chart() const { return impl_->has_chart(); }
ChartDomain MeshObject::domain() const { return impl_->chart_of(0).domain(); }
int MeshObject::chart_count() const {
  return impl_->choice.atlas ? impl_->choice.atlas->size() : impl_->choice.chart ? 1 : 0;
}
ChartDomain MeshObject::chart_domain(int chart) const {
  impl_->require_chart();
  check_chart_id(*this, chart);
  return impl_->chart_of(chart).domain();
}

std::vector<int> MeshObject::charts_at(const SurfaceCoords& coords) const {
  const SurfaceCoords c = impl_->normalized(*this, coords);
  const int face = impl_->locate_in_image(c).face;
  return impl_->choice.atlas ? impl_->choice.atlas->charts_of(face) : std::vector<int>{c.chart};
}

SurfaceCoords MeshObject::convert(const SurfaceCoords& coords, int to) const {
  const SurfaceCoords c = impl_->normalized(*this, coords);
  check_chart_id(*this, to);
  if (!impl_->choice.atlas) {  // one chart: both ids are 0, the identity
    impl_->locate_in_image(c);
    return c;
  }
  return impl_->choice.atlas->convert(c, to);
}

const SmoothShell& MeshObject::smooth_shell() const {
  tbb::collaborative_call_once(impl_->shell_once,
                               [this] { impl_->shell = std::make_unique<SmoothShell>(impl_->projector.mesh()); });
  return *impl_->shell;
}

Projection MeshObject::project(const Vec3& p, ProjectionMode mode) const {
  require(p.allFinite(), "point to project must have finite coordinates");
  if (mode == ProjectionMode::closest) return impl_->from_closest(impl_->projector.closest(p));
  impl_->require_chart();
  return impl_->from_shell(smooth_shell().project(p));
}

Projection MeshObject::project_near(const Vec3& p, const Projection& previous, ProjectionMode mode) const {
  require(p.allFinite(), "point to project must have finite coordinates");
  const int faces = static_cast<int>(impl_->projector.mesh().faces.size());
  if (previous.face < 0 || previous.face >= faces) return project(p, mode);
  if (mode == ProjectionMode::closest) {
    MeshPoint m;
    m.point = previous.point;
    m.normal = previous.normal;
    m.signed_distance = previous.coords.z;
    m.face = previous.face;
    m.barycentric = previous.barycentric;
    m.ties = previous.ties;
    return impl_->from_closest(impl_->projector.closest_near(p, m));
  }
  impl_->require_chart();
  SmoothShell::Point s;
  s.face = previous.face;
  s.barycentric = previous.barycentric;
  s.z = previous.coords.z;
  return impl_->from_shell(smooth_shell().project_near(p, s));
}

void MeshObject::project_each(std::span<const Vec3> points, ProjectionMode mode, const ProjectionSink& sink) const {
  if (mode != ProjectionMode::closest) {
    impl_->require_chart();
    smooth_shell();  // build (or fail) once, before the parallel loop
    return Object::project_each(points, mode, sink);
  }
  for (const Vec3& p : points) require(p.allFinite(), "point to project must have finite coordinates");
  // (u, v) added where each answer is found, on its thread: after the search, one after another,
  // they took ~10 % of its wall time (200k points on armadillo).
  impl_->projector.closest_each(points, [&](std::size_t i, const MeshPoint& m) { sink(i, impl_->from_closest(m)); });
}

Lifted MeshObject::lift(const SurfaceCoords& coords, ProjectionMode mode) const {
  const SurfaceCoords c = impl_->normalized(*this, coords);
  const ChartLocation loc = impl_->locate(c);
  if (mode == ProjectionMode::smooth) {
    Lifted out = smooth_shell().lift_far(loc.face, loc.barycentric, c.z);
    out.uv_distance = loc.uv_distance;
    return out;
  }
  const TriangleMesh& mesh = impl_->projector.mesh();
  const auto& f = mesh.faces[loc.face];
  const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &d = mesh.vertices[f[2]];
  const Vec3 n = (b - a).cross(d - a);
  require(n.norm() > 0, impl_->label + ": face " + std::to_string(loc.face) +
                            " is degenerate (zero area); its normal, needed to lift, is undefined");
  Lifted out;
  out.surface_point = loc.barycentric[0] * a + loc.barycentric[1] * b + loc.barycentric[2] * d;
  out.normal = n.normalized();
  out.point = out.surface_point + c.z * out.normal;
  out.face = loc.face;
  out.uv_distance = loc.uv_distance;
  return out;
}

Reach MeshObject::reach(ProjectionMode mode) const {
  if (mode == ProjectionMode::closest) {
    std::call_once(impl_->reach_once, [this] {
      impl_->closest_reach = strata::closest_reach(impl_->projector.mesh(), impl_->projector.bounds().diagonal());
    });
    return impl_->closest_reach;
  }
  const double t = smooth_shell().thickness();
  return Reach{t, t};
}

const TriangleMesh& MeshObject::mesh() const { return impl_->projector.mesh(); }
const MeshReport& MeshObject::report() const { return impl_->projector.report(); }
const MeshProjector& MeshObject::projector() const { return impl_->projector; }
const MeshChart* MeshObject::chart() const { return impl_->choice.chart ? &*impl_->choice.chart : nullptr; }
const MeshAtlas* MeshObject::atlas() const { return impl_->choice.atlas.get(); }
ChartSource MeshObject::chart_source() const {
  return impl_->has_chart() ? impl_->choice.source : ChartSource::none;
}
const std::string& MeshObject::no_chart_reason() const { return impl_->choice.reason; }
const Vec3& MeshObject::offset() const { return impl_->offset; }

}  // namespace strata
