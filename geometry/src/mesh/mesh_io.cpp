// load_mesh: CGAL's polygon-soup readers for OFF, OBJ, PLY and STL, plus the OBJ
// texture coordinates (vt) that CGAL's OBJ reader skips; quads and n-gons are triangulated.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "internal/mesh_file_check.hpp"
#include "internal/triangulate_polygons.hpp"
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

std::string format_magnitude(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

// CGAL's OBJ reader recognises "vt" lines but discards them (CGAL 5.5, IO/OBJ.h), and
// it keeps only the vertex index of each "f v/vt/vn" corner. So the texture part is
// read here, in the same face order as CGAL's reader, which emits one polygon per "f";
// each triangle of a triangulated polygon takes the texture coordinates of its corners.
void read_obj_texture_coordinates(const std::string& path, std::size_t polygons,
                                  const std::vector<detail::PolygonTriangle>& triangles, TriangleMesh& mesh) {
  std::ifstream in(path);
  std::vector<Vec2> vt;
  std::vector<std::vector<int>> face_vt;  // texture index per corner, -1 if absent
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
      std::vector<int> corner;
      std::string token;
      bool missing = false;
      while (iss >> token) {
        const auto slash = token.find('/');
        if (slash == std::string::npos || slash + 1 >= token.size() || token[slash + 1] == '/') {
          missing = true;
          corner.push_back(-1);
        } else {
          long t = std::atol(token.c_str() + slash + 1);
          if (t < 0) t = static_cast<long>(vt.size()) + t + 1;  // negative: relative to the vt read so far
          corner.push_back(t >= 1 && t <= static_cast<long>(vt.size()) + 1 ? static_cast<int>(t - 1) : -2);
        }
      }
      if (missing) ++faces_without_vt;
      face_vt.push_back(std::move(corner));
    }
  }
  if (vt.empty()) return;
  if (face_vt.size() != polygons)
    throw Error(path + ": found " + std::to_string(face_vt.size()) + " 'f' lines but CGAL read " +
                std::to_string(polygons) + " faces; cannot attach texture coordinates");
  if (faces_without_vt > 0)
    throw Error(path + ": the file has texture coordinates (vt) but " + std::to_string(faces_without_vt) +
                " faces do not reference them (expected 'f v/vt ...' on every face, or no vt at all)");
  mesh.corner_uv.resize(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const std::size_t f = triangles[t].polygon;
    for (int k = 0; k < 3; ++k) {
      const int c = triangles[t].corner[k];
      const int i = c < static_cast<int>(face_vt[f].size()) ? face_vt[f][c] : -2;
      if (i < 0 || i >= static_cast<int>(vt.size()))
        throw Error(path + ": face " + std::to_string(f) + " references a texture coordinate (vt) that is not in "
                    "the file, which has " + std::to_string(vt.size()));
      mesh.corner_uv[t][k] = vt[i];
    }
  }
  Vec2 lo = vt[0], hi = vt[0];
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

  detail::check_declared_sizes(path, ext);  // before CGAL allocates what a header promises
  std::vector<Kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  // CGAL's readers print their diagnostics on std::cerr ("Error: incorrect file format line 1");
  // they are caught here so that the command line's error stays one line, and the first one
  // becomes part of the message.
  std::ostringstream cgal_says;
  std::streambuf* const cerr_buffer = std::cerr.rdbuf(cgal_says.rdbuf());
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    std::cerr.rdbuf(cerr_buffer);
    throw Error("mesh file '" + path + "' could not be parsed: " + e.what());
  }
  std::cerr.rdbuf(cerr_buffer);
  std::string diagnostic = cgal_says.str().substr(0, cgal_says.str().find('\n'));
  diagnostic.erase(std::remove_if(diagnostic.begin(), diagnostic.end(),
                                  [](unsigned char c) { return c < 0x20 || c >= 0x7f; }),
                   diagnostic.end());  // a garbage file's bytes must not reach the terminal
  if (diagnostic.size() > 120) diagnostic = diagnostic.substr(0, 120) + "...";
  if (!ok)
    throw Error("mesh file '" + path + "' could not be parsed as " + ext.substr(1) + " (malformed or truncated file" +
                (diagnostic.empty() ? std::string() : "; CGAL: " + diagnostic) + ")");
  if (polygons.empty())
    throw Error("mesh file '" + path + "' contains no faces (" + std::to_string(points.size()) +
                " vertices): strata projects onto surfaces; a point cloud needs a surface reconstruction first");

  if (points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("mesh file '" + path + "' has " + std::to_string(points.size()) +
                " vertices; strata numbers vertices with int and takes at most 2^31 - 1");
  TriangleMesh mesh;
  mesh.vertices.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& q = points[i];
    const Vec3 v(q.x(), q.y(), q.z());
    if (!v.allFinite())
      throw Error("mesh file '" + path + "': vertex " + std::to_string(i) + " has a non-finite coordinate");
    if (v.cwiseAbs().maxCoeff() > kMaxCoordinate)
      throw Error("mesh file '" + path + "': vertex " + std::to_string(i) + " has a coordinate of magnitude " +
                  format_magnitude(v.cwiseAbs().maxCoeff()) + ", above the limit of 1e18; rescale the mesh");
    mesh.vertices.push_back(v);
  }
  for (std::size_t f = 0; f < polygons.size(); ++f)
    for (const std::size_t idx : polygons[f])
      if (idx >= points.size())
        throw Error("mesh file '" + path + "': face " + std::to_string(f) + " references vertex " +
                    std::to_string(static_cast<long long>(idx)) + " but there are " + std::to_string(points.size()) +
                    " vertices (index out of range)");
  const std::vector<detail::PolygonTriangle> triangles =
      detail::triangulate_polygons(mesh.vertices, polygons, "mesh file '" + path + "'", mesh.triangulated_polygons);
  mesh.faces.reserve(triangles.size());
  for (const auto& t : triangles) {
    const auto& poly = polygons[t.polygon];
    mesh.faces.push_back({static_cast<int>(poly[t.corner[0]]), static_cast<int>(poly[t.corner[1]]),
                          static_cast<int>(poly[t.corner[2]])});
  }
  if (ext == ".obj") read_obj_texture_coordinates(path, polygons.size(), triangles, mesh);
  return mesh;
}

}  // namespace strata
