// load_mesh: CGAL's polygon-soup readers for OFF, OBJ, PLY and STL, plus the OBJ
// texture coordinates (vt) that CGAL's OBJ reader skips.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"

namespace strata {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// CGAL's OBJ reader recognises "vt" lines but discards them (CGAL 5.5, IO/OBJ.h), and
// it keeps only the vertex index of each "f v/vt/vn" corner. So the texture part is
// read here, in the same face order as CGAL's reader, which emits one polygon per "f".
void read_obj_texture_coordinates(const std::string& path, TriangleMesh& mesh) {
  std::ifstream in(path);
  std::vector<Vec2> vt;
  std::vector<std::array<int, 3>> face_vt;  // texture index per corner, -1 if absent
  std::string line;
  std::size_t line_no = 0, faces_without_vt = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream iss(line);
    std::string tag;
    if (!(iss >> tag)) continue;
    if (tag == "vt") {
      double u, v;
      if (!(iss >> u >> v) || !std::isfinite(u) || !std::isfinite(v))
        throw Error(path + ":" + std::to_string(line_no) + ": texture coordinate line 'vt' needs two finite numbers");
      vt.emplace_back(u, v);
    } else if (tag == "f") {
      std::array<int, 3> corner{-1, -1, -1};
      std::string token;
      int k = 0;
      bool missing = false;
      while (iss >> token) {
        const auto slash = token.find('/');
        if (k < 3) {
          if (slash == std::string::npos || slash + 1 >= token.size() || token[slash + 1] == '/') {
            missing = true;
          } else {
            int t = std::atoi(token.c_str() + slash + 1);
            if (t < 0) t = static_cast<int>(vt.size()) + t + 1;  // negative: relative to the vt read so far
            corner[k] = t - 1;
          }
        }
        ++k;
      }
      if (missing) ++faces_without_vt;
      face_vt.push_back(corner);
    }
  }
  if (vt.empty()) return;
  if (face_vt.size() != mesh.faces.size())
    throw Error(path + ": found " + std::to_string(face_vt.size()) + " 'f' lines but CGAL read " +
                std::to_string(mesh.faces.size()) + " faces; cannot attach texture coordinates");
  if (faces_without_vt > 0)
    throw Error(path + ": the file has texture coordinates (vt) but " + std::to_string(faces_without_vt) +
                " faces do not reference them (expected 'f v/vt ...' on every face, or no vt at all)");
  mesh.corner_uv.resize(mesh.faces.size());
  Vec2 lo = vt[0], hi = vt[0];
  for (std::size_t f = 0; f < face_vt.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int t = face_vt[f][k];
      if (t < 0 || t >= static_cast<int>(vt.size()))
        throw Error(path + ": face " + std::to_string(f) + " references texture coordinate " + std::to_string(t + 1) +
                    " but the file has " + std::to_string(vt.size()));
      mesh.corner_uv[f][k] = vt[t];
    }
  for (const auto& f : mesh.corner_uv)
    for (const auto& uv : f) {
      lo = lo.cwiseMin(uv);
      hi = hi.cwiseMax(uv);
    }
  ChartDomain d;
  d.u_min = lo.x(), d.u_max = hi.x(), d.v_min = lo.y(), d.v_max = hi.y();
  d.v_periodic = false, d.u_poles = false;
  mesh.uv_domain = d;
}

}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error("mesh file '" + path + "' does not exist");
  if (!fs::is_regular_file(path, ec)) throw Error("mesh file '" + path + "' is not a regular file");
  {
    std::ifstream probe(path);
    if (!probe) throw Error("mesh file '" + path + "' cannot be opened for reading");
  }
  const std::string ext = lower_extension(path);
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
    throw Error("mesh file '" + path + "' has unknown extension '" + ext + "' (expected .off, .obj, .ply or .stl)");

  std::vector<Kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, polygons);
  } catch (const std::exception& e) {
    throw Error("mesh file '" + path + "' could not be parsed: " + e.what());
  }
  if (!ok) throw Error("mesh file '" + path + "' could not be parsed as " + ext.substr(1) + " (malformed or truncated file)");
  if (polygons.empty()) throw Error("mesh file '" + path + "' contains no faces (empty mesh)");

  std::size_t non_triangles = 0;
  for (const auto& poly : polygons) non_triangles += poly.size() != 3;
  if (non_triangles > 0)
    throw Error("mesh file '" + path + "' has " + std::to_string(non_triangles) + " of " +
                std::to_string(polygons.size()) +
                " polygons that are not triangles; the mesh must be triangulated first");

  TriangleMesh mesh;
  mesh.vertices.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& q = points[i];
    const Vec3 v(q.x(), q.y(), q.z());
    if (!v.allFinite())
      throw Error("mesh file '" + path + "': vertex " + std::to_string(i) + " has a non-finite coordinate");
    mesh.vertices.push_back(v);
  }
  mesh.faces.reserve(polygons.size());
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) {
      const std::size_t idx = polygons[f][k];
      if (idx >= points.size())
        throw Error("mesh file '" + path + "': face " + std::to_string(f) + " references vertex " +
                    std::to_string(static_cast<long long>(idx)) + " but there are " + std::to_string(points.size()) +
                    " vertices (index out of range)");
      tri[k] = static_cast<int>(idx);
    }
    mesh.faces.push_back(tri);
  }
  if (ext == ".obj") read_obj_texture_coordinates(path, mesh);
  return mesh;
}

}  // namespace strata
