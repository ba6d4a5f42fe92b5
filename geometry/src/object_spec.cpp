// make_object: the command line's --object SPEC.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <vector>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_chart.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/object.hpp"

namespace strata {

namespace {

constexpr const char* kForms =
    "expected egg, sphere, sphere:R, ellipsoid:A,B,C, peanut, or the path of an existing mesh file "
    "(.off, .obj, .ply, .stl)";

// The comma-separated positive numbers after "name:"; errors name the SPEC and the bad field.
std::vector<double> numbers(const std::string& spec, const std::string& list, std::size_t count,
                            const char* names) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    const std::string field = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double value = 0;
    const char* first = field.data();
    const char* last = field.data() + field.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (field.empty() || ec != std::errc() || ptr != last || !std::isfinite(value) || value <= 0)
      throw Error("object '" + spec + "': '" + field + "' is not a positive finite number (expected " + names + ")");
    out.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != count)
    throw Error("object '" + spec + "': expected " + std::to_string(count) + " number" + (count > 1 ? "s" : "") +
                " (" + names + "), got " + std::to_string(out.size()));
  return out;
}

}  // namespace

std::unique_ptr<Object> make_object(const std::string& spec, const std::string& chart, const std::string& chart_cache) {
  MeshObjectOptions mesh_options;
  mesh_options.chart = parse_chart_source(chart);
  mesh_options.chart_cache = chart_cache;
  const std::size_t colon = spec.find(':');
  const std::string head = spec.substr(0, colon);
  const bool has_args = colon != std::string::npos;
  const std::string args = has_args ? spec.substr(colon + 1) : std::string();

  const bool analytic = head == "egg" || head == "peanut" || head == "sphere" || head == "ellipsoid";
  if (analytic && mesh_options.chart != ChartSource::automatic && mesh_options.chart != ChartSource::automatic_atlas)
    throw Error("object '" + spec + "': chart source '" + chart + "' applies to meshes only; " + head +
                " has its own (u, v) chart (use auto)");
  if (head == "egg" || head == "peanut") {
    if (has_args) throw Error("object '" + spec + "': " + head + " takes no parameters; " + kForms);
    if (head == "egg") return std::make_unique<Egg>();
    return std::make_unique<Peanut>();
  }
  if (head == "sphere") {
    if (!has_args) return std::make_unique<Sphere>(1.0);
    return std::make_unique<Sphere>(numbers(spec, args, 1, "the radius R")[0]);
  }
  if (head == "ellipsoid") {
    if (!has_args) throw Error("object '" + spec + "': ellipsoid needs its semi-axes, as ellipsoid:A,B,C");
    const auto v = numbers(spec, args, 3, "the semi-axes A,B,C");
    return std::make_unique<Ellipsoid>(v[0], v[1], v[2]);
  }
  std::error_code ec;
  if (!spec.empty() && std::filesystem::is_regular_file(spec, ec)) return std::make_unique<MeshObject>(spec, mesh_options);
  std::string ext = std::filesystem::path(spec).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".off" || ext == ".obj" || ext == ".ply" || ext == ".stl")
    throw Error("object '" + spec + "': mesh file not found");
  throw Error("unknown object '" + spec + "': " + kForms);
}

}  // namespace strata
