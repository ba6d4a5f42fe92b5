#include "internal/chart_cache.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "internal/cache_file.hpp"

#ifndef STRATA_CACHE_FINGERPRINT
#error "STRATA_CACHE_FINGERPRINT (a hash of the sources of strata_geometry) is set by geometry/CMakeLists.txt"
#endif

namespace strata::detail {
namespace {

namespace fs = std::filesystem;

// Bumped when the layout changes (2: the build's fingerprint and a checksum). A build from other
// sources has another fingerprint (geometry/CMakeLists.txt): its files are misses.
constexpr char kMagic[16] = "strata-param-2\n";

// Two 64-bit FNV-1a hashes (different offsets) over the vertices' and faces' bytes: a file name
// that only this mesh, vertex for vertex and face for face, gets.
std::string mesh_key(const TriangleMesh& mesh) {
  std::uint64_t a = 14695981039346656037ull, b = 1099511628211ull * 31;
  auto add = [&](const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      a = (a ^ p[i]) * 1099511628211ull;
      b = (b ^ p[i]) * 1099511628211ull;
    }
  };
  for (const Vec3& v : mesh.vertices) add(v.data(), 3 * sizeof(double));
  for (const auto& f : mesh.faces) add(f.data(), sizeof f);
  char name[64];
  std::snprintf(name, sizeof name, "%016llx%016llx.uv", static_cast<unsigned long long>(a),
                static_cast<unsigned long long>(b));
  return name;
}

struct Header {
  char magic[16];
  char fingerprint[80];    ///< of the build that computed, checked and stored the corners
  std::uint64_t vertices, faces;
  std::uint64_t checksum;  ///< of the corners
};

std::uint64_t checksum_of(const CornerUv& uv) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto* p = reinterpret_cast<const unsigned char*>(uv.data());
  for (std::size_t i = 0; i + 8 <= uv.size() * sizeof uv[0]; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 1099511628211ull;
    h ^= h >> 29;
  }
  return h;
}

Header header_of(const TriangleMesh& mesh, const CornerUv& uv) {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  static_assert(sizeof STRATA_CACHE_FINGERPRINT <= sizeof h.fingerprint);
  std::memcpy(h.fingerprint, STRATA_CACHE_FINGERPRINT, sizeof STRATA_CACHE_FINGERPRINT);
  h.vertices = mesh.vertices.size();
  h.faces = mesh.faces.size();
  h.checksum = checksum_of(uv);
  return h;
}

}  // namespace

std::optional<CornerUv> load_cached_parameterization(const std::string& folder, const TriangleMesh& mesh) {
  if (folder.empty()) return std::nullopt;
  std::ifstream in(fs::path(folder) / mesh_key(mesh), std::ios::binary);
  if (!in) return std::nullopt;
  Header h{};
  Header want = header_of(mesh, {});
  want.checksum = 0;
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) return std::nullopt;
  const std::uint64_t checksum = h.checksum;
  h.checksum = 0;
  if (std::memcmp(&h, &want, sizeof h) != 0) return std::nullopt;
  CornerUv uv(mesh.faces.size());
  static_assert(sizeof(std::array<Vec2, 3>) == 6 * sizeof(double));
  if (!in.read(reinterpret_cast<char*>(uv.data()), static_cast<std::streamsize>(uv.size() * sizeof uv[0])))
    return std::nullopt;
  if (in.peek() != std::char_traits<char>::eof()) return std::nullopt;  // longer than this mesh's corners
  if (checksum_of(uv) != checksum) return std::nullopt;
  return uv;
}

void store_cached_parameterization(const std::string& folder, const TriangleMesh& mesh, const CornerUv& corner_uv) {
  if (folder.empty() || corner_uv.size() != mesh.faces.size()) return;
  store_cache_file(fs::path(folder) / mesh_key(mesh), [&](std::ofstream& out) {
    const Header h = header_of(mesh, corner_uv);
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.write(reinterpret_cast<const char*>(corner_uv.data()), static_cast<std::streamsize>(corner_uv.size() * sizeof corner_uv[0]));
    return static_cast<bool>(out);
  });
}

}  // namespace strata::detail
