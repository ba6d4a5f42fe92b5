// ProjectorCache: a built MeshProjector (report, internal face order, sign data, side labels,
// distance tree) as one file. Layout: a header (magic, the build's fingerprint, payload size and
// checksum), then the payload, a sequence of blocks (element count, then the raw elements). The
// start grid is not stored: it is filled on first use anyway.
#include "internal/projector_cache.hpp"

#include <CGAL/version.h>
#include <embree3/rtcore_config.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <istream>
#include <ostream>
#include <type_traits>

#include "internal/cache_file.hpp"
#include "internal/mesh_projector_impl.hpp"

#ifndef STRATA_CACHE_FINGERPRINT
#error "STRATA_CACHE_FINGERPRINT (a hash of the sources of strata_geometry) is set by geometry/CMakeLists.txt"
#endif

namespace strata::detail {

namespace {

namespace fs = std::filesystem;

// What a stored projector was built by: the fingerprint covers the projector's and validation's
// sources and the compiler and its flags; the libraries' versions are added here.
constexpr char kMagic[16] = "strata-proj-1\n";
const std::string& fingerprint() {
  static const std::string f = std::string(STRATA_CACHE_FINGERPRINT) + " CGAL " + std::to_string(CGAL_VERSION_NR) +
                               " Embree " + std::to_string(RTC_VERSION);
  return f;
}

// The fields lists below must follow MeshReport and MeshProjector::Impl: a new field fails these
// (the second is in ProjectorCache::store), and then the lists and the sizes are updated.
static_assert(sizeof(MeshReport) == 112, "MeshReport changed: update report_fields below");

// Two 64-bit lanes over 8-byte words (the tail byte by byte): the checksum and the file name.
struct Hash {
  std::uint64_t a = 0xcbf29ce484222325ull, b = 0x84222325cbf29ce4ull;
  void add(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= size; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      word(w);
    }
    for (; i < size; ++i) word(p[i] | 0x100u);
  }
  void word(std::uint64_t w) {
    a = (a ^ w) * 0x100000001b3ull;
    a ^= a >> 29;
    b = (b ^ w) * 0x9e3779b97f4a7c15ull;
    b ^= b >> 31;
  }
};

// The key of the mesh: what validation and the projector's build read of it.
Hash mesh_hash(const TriangleMesh& mesh) {
  Hash h;
  h.add(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3));
  h.add(mesh.faces.data(), mesh.faces.size() * sizeof mesh.faces[0]);
  const std::uint64_t polygons = mesh.triangulated_polygons;
  h.add(&polygons, sizeof polygons);
  return h;
}

// Smaller meshes are built in a few milliseconds: a file (~300 bytes a face) would save nothing.
constexpr std::size_t kMinFaces = 4096;

struct Header {
  char magic[16];
  char fingerprint[192];
  std::uint64_t payload_size, checksum_a, checksum_b;
};

Header make_header(std::uint64_t payload_size, const Hash& sum) {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  std::memcpy(h.fingerprint, fingerprint().data(), std::min(fingerprint().size(), sizeof h.fingerprint - 1));
  h.payload_size = payload_size;
  h.checksum_a = sum.a, h.checksum_b = sum.b;
  return h;
}

// Elements stored as their bytes: trivially copyable, or Eigen's fixed-size vectors (plain arrays of
// doubles with a user-written copy) and arrays of them.
template <class T>
constexpr bool kRaw = std::is_trivially_copyable_v<T> || std::is_same_v<T, Vec3> || std::is_same_v<T, std::array<Vec3, 3>>;

// Both stream the payload and hash it on the way, so that neither holds a copy of the file.
struct Writer {
  std::ostream& out;
  Hash sum;
  std::uint64_t size = 0;
  void bytes(const void* data, std::size_t n) {
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
    sum.add(data, n);
    size += n;
  }
  template <class T>
  void pod(const T& x) {
    static_assert(kRaw<T>);
    bytes(&x, sizeof x);
  }
  template <class T>
  void operator()(const std::vector<T>& v) {
    static_assert(kRaw<T>);
    pod(static_cast<std::uint64_t>(v.size()));
    bytes(v.data(), v.size() * sizeof(T));
  }
};

struct Reader {
  std::istream& in;
  std::uint64_t left;  ///< payload bytes not yet read: no block may claim more
  Hash sum;
  bool ok = true;
  void bytes(void* data, std::size_t n) {
    if (!ok || n > left || !in.read(static_cast<char*>(data), static_cast<std::streamsize>(n))) {
      ok = false;
      return;
    }
    sum.add(data, n);
    left -= n;
  }
  template <class T>
  void pod(T& x) {
    static_assert(kRaw<T>);
    bytes(&x, sizeof x);
  }
  template <class T>
  void operator()(std::vector<T>& v) {
    static_assert(kRaw<T>);
    std::uint64_t n = 0;
    pod(n);
    if (!ok || n > left / sizeof(T)) {
      ok = false;
      return;
    }
    v.resize(n);
    bytes(v.data(), n * sizeof(T));
  }
};

template <class IO, class Report>
void report_fields(IO& io, Report& r) {
  io.pod(r.vertices), io.pod(r.faces), io.pod(r.degenerate_faces), io.pod(r.border_edges);
  io.pod(r.non_manifold_edges), io.pod(r.non_manifold_vertices), io.pod(r.self_intersecting_pairs);
  io(r.self_intersecting_faces);
  io.pod(r.misoriented_edges), io.pod(r.components), io.pod(r.triangulated_polygons), io.pod(r.genus);
}

// Everything the construction computes after Impl::set_up, except the start grid (build_grid).
template <class IO, class M>
void built_fields(IO& io, M& m) {
  io(m.faces), io(m.orig_of), io(m.int_of), io(m.tri), io(m.vf_start), io(m.vf_faces);
  io(m.face_normal), io(m.vertex_normal), io(m.edge_normal);
  io(m.side_label), io(m.vertex_labelled), io(m.edge_face), io(m.crossing_reference);
  io(m.tree.nodes), io(m.tree.leaves), io.pod(m.tree.origin), io(m.tree.order);
}

// The arrays fit the mesh and each other: sizes, permutations, index ranges (a file that passed the
// checksum but was written by a broken run must not send a query out of bounds).
template <class M>
bool consistent(const M& m) {
  const std::size_t nf = m.mesh.faces.size(), nv = m.mesh.vertices.size();
  auto sized = [](const auto& v, std::size_t n, bool may_be_empty) { return v.size() == n || (may_be_empty && v.empty()); };
  if (!(sized(m.faces, nf, false) && sized(m.orig_of, nf, false) && sized(m.int_of, nf, false) &&
        sized(m.tri, nf, false) && sized(m.vf_start, nv + 1, false) && sized(m.face_normal, nf, false) &&
        sized(m.vertex_normal, nv, false) && sized(m.edge_normal, nf, false) && sized(m.side_label, nf, true) &&
        sized(m.vertex_labelled, nv, true) && sized(m.edge_face, nf, true) && sized(m.crossing_reference, nf, true) &&
        m.tree.order == m.orig_of && !m.tree.nodes.empty()))
    return false;
  for (std::size_t i = 0; i < nf; ++i) {
    const int o = m.orig_of[i];
    if (o < 0 || static_cast<std::size_t>(o) >= nf || m.int_of[o] != static_cast<int>(i) || m.faces[i] != m.mesh.faces[o])
      return false;
  }
  if (m.vf_start[0] != 0 || m.vf_faces.size() != static_cast<std::size_t>(m.vf_start[nv])) return false;
  for (std::size_t v = 0; v < nv; ++v)
    if (m.vf_start[v + 1] < m.vf_start[v]) return false;
  for (int f : m.vf_faces)
    if (f < 0 || static_cast<std::size_t>(f) >= nf) return false;
  for (const auto& e : m.edge_face)
    for (int f : e)
      if (f < 0 || static_cast<std::size_t>(f) >= nf) return false;
  for (const WideNode& n : m.tree.nodes) {
    if (n.count < 1 || n.count > kLanes) return false;
    for (int k = 0; k < n.count; ++k) {
      const int c = n.child[k];
      if (c >= 0 ? static_cast<std::size_t>(c) >= m.tree.nodes.size() : static_cast<std::size_t>(~c) >= m.tree.leaves.size())
        return false;
      if (n.first_face[k] < 0 || static_cast<std::size_t>(n.first_face[k]) >= nf) return false;
    }
  }
  for (const LeafBlock& b : m.tree.leaves)
    if (b.begin < 0 || b.count < 1 || b.count > 4 || static_cast<std::size_t>(b.begin) + b.count > nf) return false;
  return true;
}

}  // namespace

std::string ProjectorCache::file_name(const TriangleMesh& mesh) {
  const Hash h = mesh_hash(mesh);
  char name[64];
  std::snprintf(name, sizeof name, "%016llx%016llx.proj", static_cast<unsigned long long>(h.a),
                static_cast<unsigned long long>(h.b));
  return name;
}

std::optional<MeshProjector> ProjectorCache::load(const std::string& folder, const TriangleMesh& mesh) {
  if (folder.empty() || mesh.faces.empty()) return std::nullopt;
  std::ifstream in(fs::path(folder) / file_name(mesh), std::ios::binary);
  if (!in) return std::nullopt;
  Header h{};
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) return std::nullopt;
  const Header want = make_header(h.payload_size, Hash{h.checksum_a, h.checksum_b});
  if (std::memcmp(&h, &want, sizeof h) != 0) return std::nullopt;  // another format or another build of strata
  Reader r{in, h.payload_size, Hash{}, true};
  // The mesh first: a file of another mesh (a hash collision, a copied file) is a miss.
  TriangleMesh stored;
  std::uint64_t polygons = 0;
  r(stored.vertices), r(stored.faces), r.pod(polygons);
  if (!r.ok || polygons != mesh.triangulated_polygons || stored.vertices.size() != mesh.vertices.size() ||
      stored.faces.size() != mesh.faces.size() ||
      std::memcmp(stored.vertices.data(), mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3)) != 0 ||
      std::memcmp(stored.faces.data(), mesh.faces.data(), mesh.faces.size() * sizeof mesh.faces[0]) != 0)
    return std::nullopt;
  MeshReport report;
  report_fields(r, report);
  if (!r.ok) return std::nullopt;
  auto m = std::make_unique<MeshProjector::Impl>();
  try {
    m->set_up(mesh, std::move(report));
  } catch (...) {
    return std::nullopt;  // the mesh has no extent: it was never stored
  }
  built_fields(r, *m);
  // Whole (nothing missing, nothing after it), undamaged, and consistent.
  if (!r.ok || r.left != 0 || in.peek() != std::char_traits<char>::eof() || r.sum.a != h.checksum_a ||
      r.sum.b != h.checksum_b || !consistent(*m))
    return std::nullopt;
  m->build_grid();
  return MeshProjector(std::move(m));
}

void ProjectorCache::store(const std::string& folder, const MeshProjector& projector) {
  static_assert(sizeof(MeshProjector::Impl) == 856, "MeshProjector::Impl changed: update built_fields");
  if (folder.empty() || projector.impl_->faces.size() < kMinFaces) return;
  try {
    const MeshProjector::Impl& m = *projector.impl_;
    store_cache_file(fs::path(folder) / file_name(m.mesh), [&](std::ofstream& out) {
      Header h{};
      out.write(reinterpret_cast<const char*>(&h), sizeof h);  // a placeholder until the checksum is known
      Writer w{out, Hash{}, 0};
      w(m.mesh.vertices), w(m.mesh.faces), w.pod(static_cast<std::uint64_t>(m.mesh.triangulated_polygons));
      report_fields(w, m.report);
      built_fields(w, m);
      h = make_header(w.size, w.sum);
      out.seekp(0);
      out.write(reinterpret_cast<const char*>(&h), sizeof h);
      return static_cast<bool>(out);
    });
  } catch (...) {
    // best effort: the next run builds the projector again
  }
}

}  // namespace strata::detail
