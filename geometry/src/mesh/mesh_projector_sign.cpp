// Sign of z. Clean meshes: angle-weighted pseudo-normals (Baerentzen & Aanaes 2005) at the
// closest feature. Other meshes: generalised winding number (Jacobson et al. 2013), inside
// iff w > 1/2, evaluated with a cluster hierarchy (Barill et al. 2018): exact solid angles
// near p, the dipole (vector area) of a cluster when p is farther than kFarFactor radii.
// On closed, manifold, oriented meshes that self-intersect, w is an integer off the surface
// and constant on each side of a face that no other face cuts; such faces carry that integer
// (a label), so most queries need no w at all (build_side_labels).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>

#include "internal/edge_sides.hpp"
#include "internal/mesh_projector_impl.hpp"

namespace strata {
namespace {

constexpr double kFarFactor = 8.0;  // far field when |p - centre| > kFarFactor * cluster radius
constexpr int kLeafSize = 8;

// Signed solid angle of triangle (a, b, c) seen from p (Van Oosterom & Strackee 1983).
double solid_angle(const Vec3& p, const Vec3& a0, const Vec3& b0, const Vec3& c0) {
  const Vec3 a = a0 - p, b = b0 - p, c = c0 - p;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2 * std::atan2(num, den);
}

int build_node(const std::vector<std::array<Vec3, 3>>& tri, detail::WindingTree& t, int begin, int end) {
  const int id = static_cast<int>(t.nodes.size());
  t.nodes.emplace_back();
  detail::WindingNode node;
  node.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  node.hi = -node.lo;
  node.dipole = Vec3::Zero();
  Vec3 weighted = Vec3::Zero();
  double area = 0;
  for (int i = begin; i < end; ++i) {
    const auto& tr = tri[t.order[i]];
    const Vec3 va = 0.5 * (tr[1] - tr[0]).cross(tr[2] - tr[0]);
    const double a = va.norm();
    node.dipole += va;
    weighted += a * (tr[0] + tr[1] + tr[2]) / 3.0;
    area += a;
    for (const auto& v : tr) node.lo = node.lo.cwiseMin(v), node.hi = node.hi.cwiseMax(v);
  }
  node.center = area > 0 ? Vec3(weighted / area) : Vec3(0.5 * (node.lo + node.hi));
  node.radius = 0;
  for (int i = begin; i < end; ++i)
    for (const auto& v : tri[t.order[i]]) node.radius = std::max(node.radius, (v - node.center).norm());
  node.begin = begin, node.end = end;
  if (end - begin > kLeafSize) {
    int axis;
    (node.hi - node.lo).maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    std::nth_element(t.order.begin() + begin, t.order.begin() + mid, t.order.begin() + end, [&](int f, int g) {
      const auto &a = tri[f], &b = tri[g];
      return a[0][axis] + a[1][axis] + a[2][axis] < b[0][axis] + b[1][axis] + b[2][axis];
    });
    node.left = build_node(tri, t, begin, mid);
    node.right = build_node(tri, t, mid, end);
  }
  t.nodes[id] = node;
  return id;
}

}  // namespace

void MeshProjector::Impl::build_sign() {
  const std::size_t nf = faces.size();
  face_normal.resize(nf);
  vertex_normal.assign(mesh.vertices.size(), Vec3::Zero());
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = tri[f];
    const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
    face_normal[f] = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = t[(k + 1) % 3] - t[k], e2 = t[(k + 2) % 3] - t[k];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      vertex_normal[faces[f][k]] += angle * face_normal[f];
    }
  }
  for (auto& n : vertex_normal)
    if (n.norm() > 0) n.normalize();
  // Edge pseudo-normal: sum of the normals of the faces on the edge (two on a clean mesh).
  const std::vector<detail::EdgeSide> sides = detail::sorted_edge_sides(faces);
  edge_normal.assign(nf, {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
  detail::for_each_edge(sides, [&](std::size_t i, std::size_t j) {
    Vec3 sum = Vec3::Zero();
    for (std::size_t k = i; k < j; ++k) sum += face_normal[sides[k].face];
    if (sum.norm() > 0) sum.normalize();
    for (std::size_t k = i; k < j; ++k) edge_normal[sides[k].face][sides[k].slot] = sum;
    return true;
  });
  if (rule == SignRule::winding_number) winding_tree();  // every query may need it
}

const detail::WindingTree& MeshProjector::Impl::winding_tree() const {
  std::call_once(winding_once, [&] {
    const std::size_t nf = faces.size();
    winding.order.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) winding.order[f] = static_cast<int>(f);
    winding.nodes.clear();
    winding.nodes.reserve(2 * nf / kLeafSize + 2);
    build_node(tri, winding, 0, static_cast<int>(nf));
  });
  return winding;
}

Vec3 MeshProjector::Impl::pseudo_normal(const detail::Candidate& c) const {
  using detail::Feature;
  switch (c.tp.feature) {
    case Feature::face: return face_normal[c.face];
    case Feature::edge_ab: return edge_normal[c.face][0];
    case Feature::edge_bc: return edge_normal[c.face][1];
    case Feature::edge_ca: return edge_normal[c.face][2];
    case Feature::vertex_a: return vertex_normal[faces[c.face][0]];
    case Feature::vertex_b: return vertex_normal[faces[c.face][1]];
    case Feature::vertex_c: return vertex_normal[faces[c.face][2]];
  }
  return face_normal[c.face];
}

double MeshProjector::Impl::winding_number(const Vec3& p) const {
  const detail::WindingTree& winding = winding_tree();
  double omega = 0;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const auto& n = winding.nodes[stack[--top]];
    const Vec3 r = n.center - p;
    const double dist = r.norm();
    if (dist > kFarFactor * n.radius) {
      omega += n.dipole.dot(r) / (dist * dist * dist);  // solid angle of a far cluster (dipole term)
    } else if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const auto& t = tri[winding.order[i]];
        omega += solid_angle(p, t[0], t[1], t[2]);
      }
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return omega / (4 * std::numbers::pi);
}

}  // namespace strata

namespace strata {

void MeshProjector::Impl::build_side_labels() {
  side_label.clear();
  vertex_labelled.clear();
  if (rule != SignRule::winding_number || !report.closed() || !report.manifold() || report.misoriented_edges != 0)
    return;
  const std::size_t nf = faces.size();
  std::vector<char> defect(nf, 0);
  for (int f : report.self_intersecting_faces) defect[int_of[f]] = 1;
  for (std::size_t f = 0; f < nf; ++f)
    if (face_normal[f].squaredNorm() == 0) defect[f] = 1;
  side_label.assign(nf, kNoLabel);
  // Faces that share an edge and are not cut by another face bound the same region on their
  // outer side (manifold, consistently oriented), so one w per edge-connected patch suffices.
  edge_face.resize(nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      edge_face[f][k] = -1;
      for (int i = vf_start[a]; i < vf_start[a + 1]; ++i) {
        const int g = vf_faces[i];
        if (g != static_cast<int>(f) && (faces[g][0] == b || faces[g][1] == b || faces[g][2] == b)) edge_face[f][k] = g;
      }
    }
  std::vector<int> patch;
  for (std::size_t seed = 0; seed < nf; ++seed) {
    if (defect[seed] || side_label[seed] != kNoLabel) continue;
    patch.assign(1, static_cast<int>(seed));
    side_label[seed] = 0;  // visited; the value is set below
    for (std::size_t i = 0; i < patch.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const int g = edge_face[patch[i]][k];
        if (g >= 0 && !defect[g] && side_label[g] == kNoLabel) side_label[g] = 0, patch.push_back(g);
      }
    // w just outside the seed's centroid, at a height where the seed is still the closest face.
    int label = kNoLabel;
    for (double h = 1e-6 * diag; h > 1e-12 * diag && label == kNoLabel; h *= 1e-2) {
      const auto q = point_just_outside(static_cast<int>(seed), h);
      if (!q) continue;
      const double w = winding_number(*q);
      if (std::abs(w - std::round(w)) < 0.25) label = static_cast<int>(std::lround(w));
    }
    for (int f : patch) side_label[f] = label;
  }
  vertex_labelled.assign(mesh.vertices.size(), 1);
  for (std::size_t f = 0; f < nf; ++f)
    if (side_label[f] == kNoLabel)
      for (int v : faces[f]) vertex_labelled[v] = 0;
}

std::optional<Vec3> MeshProjector::Impl::point_just_outside(int f, double h) const {
  const auto& t = tri[f];
  const Vec3 q = (t[0] + t[1] + t[2]) / 3.0 + h * face_normal[f];
  const detail::Candidate own = evaluate(q, f);
  thread_local std::vector<detail::Candidate> near;
  near.clear();
  search(q, std::sqrt(own.d2), near);
  for (const auto& k : near)
    if (k.face != f && k.d2 <= own.d2) return std::nullopt;
  return q;
}

bool MeshProjector::Impl::inside_by_winding(const Vec3& p, const detail::Candidate& c, const Vec3& pseudo) const {
  using detail::Feature;
  if (!side_label.empty()) {
    const auto& f = faces[c.face];
    bool usable = false;
    switch (c.tp.feature) {
      case Feature::face: usable = side_label[c.face] != kNoLabel; break;
      case Feature::edge_ab: usable = edge_labelled(c.face, 0); break;
      case Feature::edge_bc: usable = edge_labelled(c.face, 1); break;
      case Feature::edge_ca: usable = edge_labelled(c.face, 2); break;
      case Feature::vertex_a: usable = vertex_labelled[f[0]]; break;
      case Feature::vertex_b: usable = vertex_labelled[f[1]]; break;
      case Feature::vertex_c: usable = vertex_labelled[f[2]]; break;
    }
    // (An edge foot needs only the edge's two faces: a face through the edge would cut them.)
    // The ball around p up to its foot holds no surface, so p is on the foot's outer side (w =
    // label) or inner side (w = label + 1), which the local pseudo-normal tells apart.
    if (usable) return side_label[c.face] + ((p - c.tp.point).dot(pseudo) < 0 ? 1 : 0) > 0;
    if (const auto w = winding_by_crossings(p, c.face)) return *w > 0;
  }
  return winding_number(p) > 0.5;
}

}  // namespace strata
