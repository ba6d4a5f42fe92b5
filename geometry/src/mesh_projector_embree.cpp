// The Embree side of MeshProjector: a float BVH over the triangles (RTC_GEOMETRY_TYPE_TRIANGLE)
// whose rtcPointQuery only proposes candidate faces; every candidate is re-evaluated in
// double precision. Float error is covered by padding the query radius.
#include <tbb/parallel_for.h>

#include <cmath>

#include "internal/mesh_projector_impl.hpp"
#include "strata/geometry/error.hpp"

namespace strata {
namespace {

struct QueryState {
  const detail::FaceBound* bound;            // per-face lower-bound data
  const std::array<Vec3, 3>* tri;            // per-face vertices
  double tie_tol;
  Vec3 p;              // query point, double, original frame
  double best;         // smallest exact distance found so far
  double slack;        // rounding allowance of the cheap lower bound
  double pad;          // absolute padding of the float radius
  std::vector<detail::Candidate>* near;
};

// Float radius that surely covers the double radius r despite the float copy of mesh and query.
float padded_radius(double r, double pad) {
  const double wide = r * (1 + 1e-6) + pad;
  float f = static_cast<float>(wide);
  if (static_cast<double>(f) < wide) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

bool point_query_callback(RTCPointQueryFunctionArguments* args) {
  auto* st = static_cast<QueryState*>(args->userPtr);
  const int f = static_cast<int>(args->primID);
  const double limit = st->best + st->tie_tol;
  // Cheap lower bound: distance to the face's bounding disc (plane distance and in-plane distance).
  const auto& b = st->bound[f];
  const Vec3 w = st->p - b.center;
  const double h = b.normal.dot(w);
  const double q2 = std::max(0.0, w.squaredNorm() - h * h);
  double lb2 = h * h;
  if (q2 > b.radius * b.radius) {
    const double q = std::sqrt(q2) - b.radius;
    lb2 += q * q;
  }
  const double lim = limit + st->slack;
  if (lb2 > lim * lim) return false;
  detail::Candidate c;
  c.face = f;
  c.tp = detail::closest_point_on_triangle(st->p, st->tri[f][0], st->tri[f][1], st->tri[f][2]);
  c.d2 = (st->p - c.tp.point).squaredNorm();
  if (c.d2 > lim * lim) return false;
  const double d = std::sqrt(c.d2);
  if (d > limit) return false;
  auto& near = *st->near;
  near.push_back(c);
  if (d < st->best) {
    st->best = d;
    const double new_limit = d + st->tie_tol;
    std::erase_if(near, [&](const detail::Candidate& k) { return std::sqrt(k.d2) > new_limit; });
    args->query->radius = padded_radius(new_limit, st->pad);
    return true;
  }
  return false;
}

}  // namespace

MeshProjector::Impl::~Impl() {
  if (scene) rtcReleaseScene(scene);
  if (device) rtcReleaseDevice(device);
}

void MeshProjector::Impl::build_embree() {
  device = rtcNewDevice(nullptr);
  if (!device) throw Error("Embree: could not create a device (rtcNewDevice failed)");
  scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), mesh.vertices.size()));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), faces.size()));
  if (!vb || !ib) throw Error("Embree: could not allocate geometry buffers");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(mesh.vertices[i][k] - origin[k]);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) ib[3 * f + k] = static_cast<unsigned>(faces[f][k]);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw Error("Embree: building the BVH failed");
}

void MeshProjector::Impl::embree_query(const Vec3& p, double radius, std::vector<detail::Candidate>& near) const {
  QueryState st{bound.data(), tri.data(), tie_tol, p, radius, 0, 0, &near};
  const Vec3 rel = p - origin;
  st.pad = 1e-6 * (rel.norm() + diag);
  st.slack = 1e-13 * (radius + rel.norm() + diag);
  RTCPointQuery q;
  q.x = static_cast<float>(rel.x());
  q.y = static_cast<float>(rel.y());
  q.z = static_cast<float>(rel.z());
  q.time = 0;
  q.radius = padded_radius(radius + tie_tol, st.pad);
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(scene, &q, &ctx, point_query_callback, &st);
}

void MeshProjector::Impl::build_grid() {
  // Cells of a box slightly larger than the mesh; each stores the face nearest its centre,
  // which bounds the distance of any query in the cell (descent then tightens the bound).
  const Vec3 margin = Vec3::Constant(0.05 * diag);
  grid_lo = box.lo - margin;
  const Vec3 ext = (box.hi + margin) - grid_lo;
  const double cell = ext.maxCoeff() / 32.0;
  for (int k = 0; k < 3; ++k) grid_dims[k] = std::max(1, static_cast<int>(std::ceil(ext[k] / cell)));
  grid_cell = Vec3::Constant(cell);
  const int n = grid_dims[0] * grid_dims[1] * grid_dims[2];
  grid_face.assign(n, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 64), [&](const tbb::blocked_range<int>& r) {
    std::vector<detail::Candidate> near;
    for (int i = r.begin(); i != r.end(); ++i) {
      const int ix = i % grid_dims[0], iy = (i / grid_dims[0]) % grid_dims[1], iz = i / (grid_dims[0] * grid_dims[1]);
      const Vec3 c = grid_lo + Vec3(ix + 0.5, iy + 0.5, iz + 0.5).cwiseProduct(grid_cell);
      const auto start = evaluate(c, 0);
      near.clear();
      near.push_back(start);
      embree_query(c, std::sqrt(start.d2), near);
      int best = near.front().face;
      double bd = near.front().d2;
      for (const auto& k : near)
        if (k.d2 < bd) bd = k.d2, best = k.face;
      grid_face[i] = best;
    }
  });
}

int MeshProjector::Impl::grid_guess(const Vec3& p) const {
  int idx[3];
  for (int k = 0; k < 3; ++k) {
    const double t = (p[k] - grid_lo[k]) / grid_cell[k];
    idx[k] = t <= 0 ? 0 : t >= grid_dims[k] - 1 ? grid_dims[k] - 1 : static_cast<int>(t);
  }
  return grid_face[idx[0] + grid_dims[0] * (idx[1] + grid_dims[1] * idx[2])];
}

}  // namespace strata
