#include "internal/chart_cache.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace strata::detail {
namespace {

namespace fs = std::filesystem;

// Bumped whenever the parameterisation could give other corners for the same mesh.
constexpr char kMagic[16] = "strata-param-1\n";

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
  std::uint64_t vertices, faces;
};

Header header_of(const TriangleMesh& mesh) {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.vertices = mesh.vertices.size();
  h.faces = mesh.faces.size();
  return h;
}

}  // namespace

std::optional<CornerUv> load_cached_parameterization(const std::string& folder, const TriangleMesh& mesh) {
  if (folder.empty()) return std::nullopt;
  std::ifstream in(fs::path(folder) / mesh_key(mesh), std::ios::binary);
  if (!in) return std::nullopt;
  Header h{};
  const Header want = header_of(mesh);
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h) || std::memcmp(&h, &want, sizeof h) != 0) return std::nullopt;
  CornerUv uv(mesh.faces.size());
  static_assert(sizeof(std::array<Vec2, 3>) == 6 * sizeof(double));
  if (!in.read(reinterpret_cast<char*>(uv.data()), static_cast<std::streamsize>(uv.size() * sizeof uv[0])))
    return std::nullopt;
  if (in.peek() != std::char_traits<char>::eof()) return std::nullopt;  // longer than this mesh's corners
  return uv;
}

void store_cached_parameterization(const std::string& folder, const TriangleMesh& mesh, const CornerUv& corner_uv) {
  if (folder.empty() || corner_uv.size() != mesh.faces.size()) return;
  std::error_code ec;
  fs::create_directories(folder, ec);
  const fs::path target = fs::path(folder) / mesh_key(mesh);
  const fs::path tmp = target.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    const Header h = header_of(mesh);
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.write(reinterpret_cast<const char*>(corner_uv.data()), static_cast<std::streamsize>(corner_uv.size() * sizeof corner_uv[0]));
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace strata::detail
