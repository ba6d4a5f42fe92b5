// Radial chart: latitude/longitude of the direction from the volume centroid, for meshes
// that are star-shaped from it. Star-shapedness is decided twice: exactly (CGAL orientation
// predicate: every face plane has the centre strictly on its inner side, so the radial map
// is a local homeomorphism) and by ray casting (Embree: every ray from the centre through a
// vertex or a face centroid crosses the surface once, so the covering has degree one).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <embree3/rtcore.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <sstream>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_chart.hpp"
#include "charts/latitude_longitude.hpp"

namespace strata {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr double kPi = std::numbers::pi;

std::string fmt(const Vec3& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// Brings an angle difference into (-pi, pi].
double wrap(double a) {
  a = std::fmod(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  if (a > kPi) a -= 2 * kPi;
  return a;
}

// v + 2 pi k nearest to `ref`; computed as v plus a whole number of periods so that corners of
// one vertex in different faces carry bit-identical coordinates.
double unwrap_near(double v, double ref) { return v + 2 * kPi * std::round((ref - v) / (2 * kPi)); }

// Embree context extended with the list of ray parameters of all hits along one ray.
struct HitCollector {
  RTCIntersectContext context;
  std::vector<float>* hits;
};

void collect_all_hits(const RTCFilterFunctionNArguments* args) {
  auto* self = reinterpret_cast<HitCollector*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    self->hits->push_back(RTCRayN_tfar(args->ray, args->N, i));
    args->valid[i] = 0;  // reject, so that traversal goes on to every crossing
  }
}

// Counts the distinct crossings of the ray from the origin along dir (hits closer than
// 1e-4 relative are one crossing: a ray through a vertex or edge meets several faces there).
int crossings(RTCScene scene, const Vec3& dir, std::vector<float>& hits, double expected_t, bool& off_target) {
  hits.clear();
  HitCollector c;
  rtcInitIntersectContext(&c.context);
  c.hits = &hits;
  RTCRayHit rh;
  rh.ray.org_x = rh.ray.org_y = rh.ray.org_z = 0.f;
  rh.ray.dir_x = static_cast<float>(dir.x());
  rh.ray.dir_y = static_cast<float>(dir.y());
  rh.ray.dir_z = static_cast<float>(dir.z());
  rh.ray.tnear = 0.f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0.f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &c.context, &rh);
  std::sort(hits.begin(), hits.end());
  int n = 0;
  double last = -1;
  off_target = false;
  for (float t : hits) {
    if (n == 0 || t - last > 1e-4 * std::max<double>(t, 1e-30)) ++n;
    last = t;
    if (expected_t > 0 && std::abs(t - expected_t) > 1e-4 * expected_t) off_target = true;
  }
  return n;
}

}  // namespace

Vec3 volume_centroid(const TriangleMesh& mesh) {
  require(!mesh.faces.empty(), "volume centroid of an empty mesh");
  // Relative to a vertex-bounding-box centre, so that far-away meshes keep their precision.
  Box3 box;
  for (const Vec3& p : mesh.vertices) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  const Vec3 o = box.center();
  double volume = 0;
  Vec3 moment = Vec3::Zero();
  for (const auto& f : mesh.faces) {
    const Vec3 a = mesh.vertices[f[0]] - o, b = mesh.vertices[f[1]] - o, c = mesh.vertices[f[2]] - o;
    const double v6 = a.dot(b.cross(c));  // 6 x signed volume of the tetrahedron (o, a, b, c)
    volume += v6;
    moment += v6 * (a + b + c);
  }
  require(std::abs(volume) > 0, "mesh encloses no volume; a volume centroid needs a closed mesh");
  return o + moment / (4 * volume);
}

ChartAttempt radial_chart(const TriangleMesh& mesh, const MeshReport& report) {
  ChartAttempt out;
  if (mesh.faces.empty()) {
    out.reason = "mesh has no faces";
    return out;
  }
  if (!report.closed()) {
    out.reason = "mesh is open (" + std::to_string(report.border_edges) +
                 " border edges); a radial chart needs a closed star-shaped mesh";
    return out;
  }
  Vec3 c;
  try {
    c = volume_centroid(mesh);
  } catch (const Error& e) {
    out.reason = e.what();
    return out;
  }
  out.centre = c;

  // 1. Exact: the centre lies strictly on the inner side of every (outward) face plane.
  const K::Point_3 kc(c.x(), c.y(), c.z());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &d = mesh.vertices[t[2]];
    const auto o = CGAL::orientation(K::Point_3(a.x(), a.y(), a.z()), K::Point_3(b.x(), b.y(), b.z()),
                                     K::Point_3(d.x(), d.y(), d.z()), kc);
    if (o != CGAL::NEGATIVE) {
      out.reason = "mesh is not star-shaped from its volume centroid " + fmt(c) + ": the plane of face " +
                   std::to_string(f) + (o == CGAL::ZERO ? " passes through the centre" : " faces the centre");
      return out;
    }
  }

  // 2. Ray casting: each ray from the centre through a vertex / face centroid crosses the mesh once.
  {
    RTCDevice device = rtcNewDevice(nullptr);
    require(device != nullptr, "Embree device could not be created");
    RTCScene scene = rtcNewScene(device);
    // Robust traversal is watertight: a ray through a vertex or edge still meets an adjacent face.
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(mesh.vertices[i][k] - c[k]);
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), mesh.faces.size()));
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      for (int k = 0; k < 3; ++k) ib[3 * f + k] = static_cast<unsigned>(mesh.faces[f][k]);
    rtcSetGeometryIntersectFilterFunction(geom, collect_all_hits);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);

    std::vector<float> hits;
    std::string failure;
    // Returns the number of crossings; records a failure unless it is one (or zero when allowed).
    auto test = [&](const Vec3& target, const std::string& what, bool allow_miss) {
      const Vec3 d = target - c;
      const double r = d.norm();
      bool off = false;
      const int n = crossings(scene, d / r, hits, r, off);
      if ((n == 0 && allow_miss) && !off) return 0;
      if (n != 1 || off) {
        std::ostringstream s;
        s << "mesh is not star-shaped from its volume centroid " << fmt(c) << ": the ray from the centre through "
          << what << " crosses the surface " << n << " times";
        failure = s.str();
      }
      return n;
    };
    auto centroid = [&](std::size_t f) {
      const auto& t = mesh.faces[f];
      return Vec3((mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3);
    };
    for (std::size_t i = 0; i < mesh.vertices.size() && failure.empty(); ++i) {
      if (test(mesh.vertices[i], "vertex " + std::to_string(i), true) != 0) continue;
      // Float rounding can let a ray aimed exactly at a vertex slip between its faces; then aim
      // just inside each incident face instead (1e-3 of the way to its centroid, clear of float rounding).
      for (std::size_t f = 0; f < mesh.faces.size() && failure.empty(); ++f)
        for (int k = 0; k < 3; ++k)
          if (mesh.faces[f][k] == static_cast<int>(i))
            test(mesh.vertices[i] + 1e-3 * (centroid(f) - mesh.vertices[i]),
                 "vertex " + std::to_string(i) + " (next to face " + std::to_string(f) + ")", false);
    }
    for (std::size_t f = 0; f < mesh.faces.size() && failure.empty(); ++f)
      test(centroid(f), "the centroid of face " + std::to_string(f), false);
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
    if (!failure.empty()) {
      out.reason = failure;
      return out;
    }
  }

  // 3. Corner (u, v): latitude and longitude of each vertex direction.
  std::vector<Vec3> directions(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) directions[i] = mesh.vertices[i] - c;
  ChartAttempt ll = latitude_longitude_chart(mesh, directions, "radial chart");
  ll.centre = c;
  return ll;
}

ChartAttempt latitude_longitude_chart(const TriangleMesh& mesh, const std::vector<Vec3>& directions,
                                      const std::string& what) {
  ChartAttempt out;
  struct Dir {
    double u = 0, v = 0;
    bool pole = false;
    Vec3 d;
  };
  std::vector<Dir> dirs(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    Dir& q = dirs[i];
    q.d = directions[i];
    const double rho = std::hypot(q.d.x(), q.d.y());
    q.u = std::atan2(q.d.z(), rho);
    q.v = std::atan2(q.d.y(), q.d.x());
    if (rho <= 1e-12 * q.d.norm()) {  // on the polar axis: longitude undefined
      q.pole = true;
      q.u = q.d.z() > 0 ? kPi / 2 : -kPi / 2;
      q.v = 0;
    }
  }

  out.corner_uv.resize(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const Dir* q[3] = {&dirs[t[0]], &dirs[t[1]], &dirs[t[2]]};
    auto& uv = out.corner_uv[f];
    // Does the polar axis pass through the (closed) face? Then the face's xy shadow holds the origin.
    bool ccw = true, cw = true;
    for (int e = 0; e < 3; ++e) {
      const Vec3 &a = q[e]->d, &b = q[(e + 1) % 3]->d;
      const double s = a.x() * b.y() - a.y() * b.x();
      const double tol = 1e-12 * std::hypot(a.x(), a.y()) * std::hypot(b.x(), b.y());
      if (s < -tol) ccw = false;
      if (s > tol) cw = false;
    }
    const double mean_z = q[0]->d.z() + q[1]->d.z() + q[2]->d.z();
    const bool north = ccw && mean_z > 0, south = cw && mean_z < 0;
    if (north || south) {
      // Pole face: its true image is bounded by the pole line u = +-pi/2, which a linear
      // triangle cannot follow. Keep the edge spanning the widest longitude gap (continuous
      // with its neighbour) and put the third corner on the pole line in the middle of that gap.
      // The rest of the cap is uncovered; locate() clamps there (docs/mesh-charts.md).
      int best = -1;
      double best_gap = 0;
      for (int e = 0; e < 3; ++e) {
        const Dir &a = *q[e], &b = *q[(e + 1) % 3];
        if (a.pole || b.pole) continue;
        const double g = wrap(b.v - a.v);
        if (best < 0 || (north ? g > best_gap : g < best_gap)) {
          best = e;
          best_gap = g;
        }
      }
      if (best < 0 || (north ? best_gap <= 0 : best_gap >= 0)) {
        out.reason = what + ": pole face " + std::to_string(f) + " is degenerate";
        out.corner_uv.clear();
        return out;
      }
      const int i = best, j = (best + 1) % 3, k = (best + 2) % 3;
      uv[i] = Vec2(q[i]->u, q[i]->v);
      uv[j] = Vec2(q[j]->u, unwrap_near(q[j]->v, q[i]->v + best_gap));
      uv[k] = Vec2(north ? kPi / 2 : -kPi / 2, q[i]->v + 0.5 * best_gap);
      continue;
    }
    // Ordinary face (possibly across the seam v = +-pi): unwrap the longitudes next to a reference corner.
    int ref = 0;
    while (ref < 3 && q[ref]->pole) ++ref;
    if (ref == 3) {
      out.reason = what + ": face " + std::to_string(f) + " lies on the polar axis";
      out.corner_uv.clear();
      return out;
    }
    double vmean = 0;
    int n = 0;
    for (int k = 0; k < 3; ++k)
      if (!q[k]->pole) {
        vmean += unwrap_near(q[k]->v, q[ref]->v);
        ++n;
      }
    vmean /= n;
    for (int k = 0; k < 3; ++k)
      uv[k] = Vec2(q[k]->u, q[k]->pole ? vmean : unwrap_near(q[k]->v, q[ref]->v));
  }

  out.domain.u_min = -kPi / 2;
  out.domain.u_max = kPi / 2;
  out.domain.v_min = -kPi;
  out.domain.v_max = kPi;
  out.domain.v_periodic = true;
  out.domain.u_poles = true;

  // Bijectivity of the piecewise-linear result is checked when the MeshChart is built.
  out.ok = true;
  return out;
}

}  // namespace strata
