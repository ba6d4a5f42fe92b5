// Smooth shell map on triangle meshes: lift and its exact inverse (docs/smooth-shell.md).
#include "strata/geometry/smooth_shell.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "internal/closest_point_triangle.hpp"
#include "smooth_shell_detail.hpp"
#include "strata/geometry/error.hpp"

namespace strata {

using smooth_detail::FaceFrame;
using smooth_detail::FaceHit;

namespace {

// A candidate counts as containing p when its barycentrics are >= -kBaryTol: points on
// shared edges/vertices are found from every incident face despite rounding.
constexpr double kBaryTol = 1e-9;
// Vertex normals closer than ~84 degrees to an incident face's plane get repaired.
constexpr double kFoldDot = 0.1;

std::string fmt_point(const Vec3& p) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

}  // namespace

struct SmoothShell::Impl {
  TriangleMesh mesh;
  std::vector<Vec3> normals;          // fibre directions: smoothed, fold-repaired unit vertex normals
  std::vector<Vec3> surface_normals;  // angle-weighted, fold-repaired unit vertex normals (Lifted::normal)
  std::vector<double> far_start;      // tau_k (lift_far)
  std::vector<FaceFrame> frames;
  std::vector<int> vf_offset, vf_ids;  // vertex -> incident faces (CSR)
  smooth_detail::ThicknessLimits limits;
  smooth_detail::BoxBvh bvh;           // prism boxes at |z| <= each face's thickness (padded)
  double diagonal = 0;
  std::vector<int> folded;            // faces left out of the shell (see docs)

  // Deterministic preference among valid hits: most interior, then smallest face.
  static bool better(const FaceHit& a, int fa, const FaceHit& b, int fb) {
    if (!b.found) return true;
    if (a.min_b != b.min_b) return a.min_b > b.min_b;
    return fa < fb;
  }
  FaceHit solve(int f, const Vec3& p) const {
    return smooth_detail::solve_face(frames[f], p, limits.face_thickness[f]);
  }
  void ring(int f, std::vector<int>& out) const {
    out.clear();
    for (int v : mesh.faces[f])
      for (int k = vf_offset[v]; k < vf_offset[v + 1]; ++k) out.push_back(vf_ids[k]);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  Point to_point(int f, const FaceHit& h) const { return Point{f, h.b, h.z}; }
  [[noreturn]] void outside(const Vec3& p) const;
};

SmoothShell::SmoothShell(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.mesh = mesh;
  const int nv = static_cast<int>(mesh.vertices.size());
  const int nf = static_cast<int>(mesh.faces.size());
  require(nv > 0 && nf > 0, "smooth shell: the mesh is empty (it needs vertices and triangles)");
  Box3 box;
  for (int v = 0; v < nv; ++v) {
    require(mesh.vertices[v].allFinite(),
            "smooth shell: vertex " + std::to_string(v) + " has a non-finite coordinate");
    box.lo = box.lo.cwiseMin(mesh.vertices[v]);
    box.hi = box.hi.cwiseMax(mesh.vertices[v]);
  }
  m.diagonal = box.diagonal();
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.faces[f])
      require(v >= 0 && v < nv, "smooth shell: face " + std::to_string(f) + " has vertex index " +
                                    std::to_string(v) + " outside [0, " + std::to_string(nv) + ")");

  // Angle-weighted vertex normals (Thuermer-Wuethrich): independent of how a flat region
  // is triangulated, and the pseudo-normal of the closest-point sign test.
  m.normals.assign(nv, Vec3::Zero());
  std::vector<char> degenerate(nf, 0);
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh.faces[f];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 cr = (b - a).cross(c - a);
    const double longest2 = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
    if (!(cr.norm() > 1e-12 * longest2)) {
      degenerate[f] = 1;  // no normal: contributes nothing, skipped by project and thickness
      continue;
    }
    const Vec3 nrm = cr.normalized();
    for (int k = 0; k < 3; ++k) {
      const Vec3& o = mesh.vertices[t[k]];
      const Vec3 e1 = mesh.vertices[t[(k + 1) % 3]] - o, e2 = mesh.vertices[t[(k + 2) % 3]] - o;
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      m.normals[t[k]] += angle * nrm;
    }
  }
  std::vector<char> used(nv, 0);
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.faces[f]) used[v] = 1;
  std::vector<std::vector<Vec3>> incident(nv);  // unit normals of the incident faces
  for (int f = 0; f < nf; ++f) {
    if (degenerate[f]) continue;
    const auto& t = mesh.faces[f];
    const Vec3 nrm = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).normalized();
    for (int v : t) incident[v].push_back(nrm);
  }
  // Real meshes fold (cow, armadillo): a vertex normal can be at >= 90 degrees to an incident
  // face, where the shell map is not invertible. There the normal becomes the direction that
  // maximises the smallest dot product with the incident face normals.
  auto repair_fold = [&](int v, Vec3& n) {
    if (used[v] && !incident[v].empty() && !(smooth_detail::min_dot(n, incident[v]) > kFoldDot))
      n = smooth_detail::most_visible_direction(incident[v], n);
  };
  for (int v = 0; v < nv; ++v) {
    const double len = m.normals[v].norm();
    if (len > 0) m.normals[v] /= len;
    repair_fold(v, m.normals[v]);
    if (used[v] && !(m.normals[v].norm() > 0))
      throw Error("smooth shell: vertex " + std::to_string(v) +
                  " has no normal (its faces are degenerate or cancel out); repair the mesh or use closest mode");
    // unused vertices keep the zero vector: no face lifts them
  }
  // The fibres: the normals smoothed along the surface (docs/smooth-shell.md, "Fibres"), so that
  // the shell is as thick as the shape allows rather than the creases of the triangulation, then
  // repaired where that folds as above. The surface normals stay for Lifted::normal.
  m.surface_normals = m.normals;
  m.normals = smooth_detail::smoothed_normals(mesh, m.surface_normals, smooth_detail::kFibreSmoothing * m.diagonal);
  for (int v = 0; v < nv; ++v) repair_fold(v, m.normals[v]);

  m.frames.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh.faces[f];
    FaceFrame& fr = m.frames[f];
    fr.v0 = mesh.vertices[t[0]];
    fr.E1 = mesh.vertices[t[1]] - fr.v0;
    fr.E2 = mesh.vertices[t[2]] - fr.v0;
    fr.n0 = m.normals[t[0]];
    fr.N1 = m.normals[t[1]] - fr.n0;
    fr.N2 = m.normals[t[2]] - fr.n0;
    fr.degenerate = degenerate[f];
    // Folded corner: the prism's Jacobian det(E1, E2, n_k) is <= 0 already at z = 0.
    if (!fr.degenerate) {
      const Vec3 cr = fr.E1.cross(fr.E2);
      for (int k = 0; k < 3; ++k)
        if (!(cr.dot(m.normals[t[k]]) > 1e-12 * cr.norm())) fr.folded = true;
    }
    if (fr.folded) m.folded.push_back(f);
  }

  m.vf_offset.assign(nv + 1, 0);
  for (const auto& t : mesh.faces)
    for (int v : t) ++m.vf_offset[v + 1];
  for (int v = 0; v < nv; ++v) m.vf_offset[v + 1] += m.vf_offset[v];
  m.vf_ids.resize(m.vf_offset[nv]);
  std::vector<int> fill(m.vf_offset.begin(), m.vf_offset.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.faces[f]) m.vf_ids[fill[v]++] = f;

  m.limits = smooth_detail::compute_thickness(mesh, m.frames, m.normals, m.diagonal);
  m.far_start = smooth_detail::far_starts(mesh, m.limits.face_thickness);
  if (!(m.limits.thickness > 0))
    throw Error("smooth shell: the computed shell thickness is zero (Jacobian limit " +
                std::to_string(m.limits.jacobian) + ", overlap limit " + std::to_string(m.limits.overlap) +
                "); the mesh has prisms that touch at the surface - repair it or use closest mode");

  // Pad the boxes so hits accepted with the barycentric/z slack are inside their box.
  const double pad = 1e-8 * m.diagonal;
  std::vector<Box3> boxes(nf);
  for (int f = 0; f < nf; ++f) {
    boxes[f] = smooth_detail::prism_box(m.frames[f], m.limits.face_thickness[f]);
    boxes[f].lo.array() -= pad;
    boxes[f].hi.array() += pad;
  }
  m.bvh.build(boxes);
}

SmoothShell::~SmoothShell() = default;
SmoothShell::SmoothShell(SmoothShell&&) noexcept = default;
SmoothShell& SmoothShell::operator=(SmoothShell&&) noexcept = default;

Lifted SmoothShell::lift(int face, const Vec3& barycentric, double z) const {
  const Impl& m = *impl_;
  // The messages are built only on failure: this is the planner's hot path (fingertip lifts).
  if (face < 0 || face >= static_cast<int>(m.mesh.faces.size()))
    throw Error("smooth lift: face " + std::to_string(face) + " is not in [0, " + std::to_string(m.mesh.faces.size()) +
                ")");
  require(barycentric.allFinite() && std::isfinite(z), "smooth lift: barycentric coordinates and z must be finite");
  if (!(std::abs(barycentric.sum() - 1) <= 1e-9 && barycentric.minCoeff() >= -1e-9))
    throw Error("smooth lift: barycentric coordinates must be >= 0 and sum to 1, got " + fmt_point(barycentric));
  const auto& t = m.mesh.faces[face];
  Lifted out;
  Vec3 n = Vec3::Zero(), sn = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    out.surface_point += barycentric[k] * m.mesh.vertices[t[k]];
    n += barycentric[k] * m.normals[t[k]];
    sn += barycentric[k] * m.surface_normals[t[k]];
  }
  // x = sum b_k (v_k + z n_k) = x(b) + z N(b): linear in b for fixed z.
  out.point = out.surface_point + z * n;
  const double len = sn.norm();
  if (!(len > 0 && n.norm() > 0)) throw Error("smooth lift: the interpolated normal vanishes on face " + std::to_string(face));
  out.normal = sn / len;
  out.face = face;
  return out;
}

Lifted SmoothShell::lift_far(int face, const Vec3& barycentric, double z) const {
  const Impl& m = *impl_;
  if (face < 0 || face >= static_cast<int>(m.mesh.faces.size())) return lift(face, barycentric, z);  // throws
  const auto& t = m.mesh.faces[face];
  double start = 0;
  for (int k = 0; k < 3; ++k) start += barycentric[k] * m.far_start[static_cast<std::size_t>(t[k])];
  // One lift, at z or at the top (bottom) of the shell; lift checks the arguments.
  const double s = std::clamp(z, -start, start);
  Lifted out = lift(face, barycentric, s);
  if (s == z) return out;
  // Above the shell: from its top (or bottom) on along the unit fibre direction, so that the
  // height stays close to the distance from the surface where the fibres diverge (and shrink).
  Vec3 n = Vec3::Zero();
  for (int k = 0; k < 3; ++k) n += barycentric[k] * m.normals[static_cast<std::size_t>(t[k])];
  const double len = n.norm();
  const Vec3 dir = len > 0 ? Vec3(n / len) : out.normal;
  out.point += (z - s) * dir;
  return out;
}

double SmoothShell::far_start(int vertex) const { return impl_->far_start.at(static_cast<std::size_t>(vertex)); }

const std::vector<Vec3>& SmoothShell::surface_normals() const { return impl_->surface_normals; }

void SmoothShell::Impl::outside(const Vec3& p) const {
  std::ostringstream msg;
  msg.precision(6);
  if (!p.allFinite()) throw Error("smooth projection: the point " + fmt_point(p) + " is not finite");
  int nearest_face = -1;
  double nearest = std::numeric_limits<double>::infinity();
  const double d = bvh.nearest(p, [&](int f) {
    const auto& t = mesh.faces[f];
    const double e = (p - detail::closest_point_on_triangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]).point)
                         .norm();
    if (e < nearest) nearest = e, nearest_face = f;
    return e;
  });
  const double there = nearest_face >= 0 ? limits.face_thickness[nearest_face] : limits.thickness;
  msg << "smooth projection: the point " << fmt_point(p) << " is outside the smooth shell of the mesh: "
      << "its distance to the mesh is " << d << ", the shell half-thickness there is " << there
      << " (|z| <= " << there << "; " << limits.thickness << " everywhere); move the point closer or use closest mode";
  throw Error(msg.str());
}

SmoothShell::Point SmoothShell::project(const Vec3& p) const {
  const Impl& m = *impl_;
  if (!p.allFinite()) m.outside(p);
  FaceHit best;
  int best_face = -1;
  m.bvh.containing(p, [&](int f) {
    const FaceHit h = m.solve(f, p);
    if (h.found && h.min_b >= -kBaryTol && Impl::better(h, f, best, best_face)) {
      best = h;
      best_face = f;
    }
  });
  if (best_face < 0) m.outside(p);
  return m.to_point(best_face, best);
}

SmoothShell::Point SmoothShell::project_near(const Vec3& p, const Point& previous) const {
  const Impl& m = *impl_;
  const int nf = static_cast<int>(m.mesh.faces.size());
  if (!p.allFinite()) m.outside(p);
  if (previous.face < 0 || previous.face >= nf) return project(p);
  // Walk over one-rings towards the face whose solution is most interior. Once a face
  // contains p, every other face that could tie shares the foot point, hence a vertex of
  // that face, so its one-ring decides with the same rule as project().
  std::vector<int> ring;
  int center = previous.face;
  double center_score = -1e300;
  for (int step = 0; step < 16; ++step) {
    m.ring(center, ring);
    FaceHit best, walk;
    int best_face = -1, walk_face = -1;
    for (int f : ring) {
      const FaceHit h = m.solve(f, p);
      if (!h.found) continue;
      if (h.min_b >= -kBaryTol && Impl::better(h, f, best, best_face)) {
        best = h;
        best_face = f;
      }
      if (Impl::better(h, f, walk, walk_face)) {
        walk = h;
        walk_face = f;
      }
    }
    if (best_face >= 0) {
      if (best_face != center) {
        m.ring(best_face, ring);
        for (int f : ring) {
          const FaceHit h = m.solve(f, p);
          if (h.found && h.min_b >= -kBaryTol && Impl::better(h, f, best, best_face)) {
            best = h;
            best_face = f;
          }
        }
      }
      return m.to_point(best_face, best);
    }
    if (walk_face < 0 || walk_face == center || !(walk.min_b > center_score)) break;
    center = walk_face;
    center_score = walk.min_b;
  }
  return project(p);
}

double SmoothShell::thickness() const { return impl_->limits.thickness; }
double SmoothShell::face_thickness(int face) const {
  require(face >= 0 && face < static_cast<int>(impl_->limits.face_thickness.size()),
          "smooth shell: face " + std::to_string(face) + " does not exist");
  return impl_->limits.face_thickness[face];
}
const std::vector<Vec3>& SmoothShell::vertex_normals() const { return impl_->normals; }
double SmoothShell::jacobian_limit() const { return impl_->limits.jacobian; }
double SmoothShell::overlap_limit() const { return impl_->limits.overlap; }
long SmoothShell::intersecting_pairs() const { return impl_->limits.intersecting_pairs; }
const std::vector<int>& SmoothShell::folded_faces() const { return impl_->folded; }
const std::vector<int>& SmoothShell::defect_faces() const { return impl_->limits.defect_faces; }
const TriangleMesh& SmoothShell::mesh() const { return impl_->mesh; }

double SmoothShell::distance(const Vec3& p) const {
  const Impl& m = *impl_;
  require(p.allFinite(), "smooth shell distance: the point " + fmt_point(p) + " is not finite");
  return m.bvh.nearest(p, [&](int f) {
    const auto& t = m.mesh.faces[f];
    return (p - detail::closest_point_on_triangle(p, m.mesh.vertices[t[0]], m.mesh.vertices[t[1]], m.mesh.vertices[t[2]]).point)
        .norm();
  });
}

}  // namespace strata
