// Which chart a mesh gets: texture coordinates, else radial, else a disk parameterisation, else an
// atlas of charts, else none.
#include "internal/chart_cache.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_atlas.hpp"
#include "strata/geometry/mesh_chart.hpp"

namespace strata {

namespace {

std::optional<MeshChart> try_build(ChartAttempt a, const std::string& label, std::string& why) {
  if (!a.ok) {
    why = a.reason;
    return std::nullopt;
  }
  if (a.chart) return std::move(a.chart);  // built and checked by the attempt
  try {
    return MeshChart(a.corner_uv, a.domain, label);
  } catch (const Error& e) {
    why = e.what();
    return std::nullopt;
  }
}

// A disk parameterisation from the cache (checked by this build before it was stored: not again),
// else computed (and stored).
ChartAttempt cached_parameterization(const TriangleMesh& mesh, const MeshReport& report, const std::string& folder) {
  if (std::optional<detail::CornerUv> uv = detail::load_cached_parameterization(folder, mesh)) {
    ChartAttempt a;
    a.ok = true;
    a.chart = detail::CheckedChart::make(*uv, a.domain);  // the default domain, [0, 1]^2, as computed
    a.corner_uv = std::move(*uv);
    return a;
  }
  ChartAttempt a = parameterization_chart(mesh, report);
  if (a.ok && a.chart) detail::store_cached_parameterization(folder, mesh, a.corner_uv);
  return a;
}

}  // namespace

ChartChoice choose_chart(const TriangleMesh& mesh, const MeshReport& report, ChartSource request,
                         const std::string& label, const std::string& cache_folder) {
  ChartChoice out;
  std::string why;
  auto explicit_failure = [&](const char* what) {
    throw Error(label + ": no " + std::string(what) + " (u, v) chart: " + why);
  };

  const bool automatic = request == ChartSource::automatic || request == ChartSource::automatic_atlas;
  if (request == ChartSource::none) {
    out.reason = label + ": the (u, v) chart was turned off (chart source none)";
    return out;
  }
  if (request == ChartSource::texture || automatic) {
    if (mesh.has_uv() && mesh.uv_domain) {
      try {
        out.chart.emplace(mesh, label);
        out.source = ChartSource::texture;
        return out;
      } catch (const Error& e) {
        why = e.what();
      }
    } else {
      why = "the file has no texture coordinates (vt)";
    }
    if (request == ChartSource::texture) explicit_failure("texture");
  }
  if (request == ChartSource::radial || automatic) {
    out.chart = try_build(radial_chart(mesh, report), label, why);
    if (out.chart) {
      out.source = ChartSource::radial;
      return out;
    }
    if (request == ChartSource::radial) explicit_failure("radial");
  }
  if (request == ChartSource::spherical) {
    out.chart = try_build(spherical_chart(mesh, report), label, why);
    if (out.chart) {
      out.source = ChartSource::spherical;
      return out;
    }
    explicit_failure("spherical");
  }
  if (request == ChartSource::parameterization || request == ChartSource::automatic) {
    out.chart = try_build(cached_parameterization(mesh, report, cache_folder), label, why);
    if (out.chart) {
      out.source = ChartSource::parameterization;
      return out;
    }
    if (request == ChartSource::parameterization) explicit_failure("parameterization");
  }
  if (request == ChartSource::atlas || automatic) {
    auto atlas = std::make_shared<const MeshAtlas>(mesh, AtlasOptions{}, label);
    if (atlas->size() > 0) {
      out.atlas = std::move(atlas);
      out.source = ChartSource::atlas;
      return out;
    }
    why = "no face could be put in a chart (all " + std::to_string(mesh.faces.size()) + " are degenerate)";
    if (request == ChartSource::atlas) explicit_failure("atlas");
  }
  // automatic, nothing worked (only a mesh of degenerate faces gets no atlas).
  out.reason = label + ": mesh has no (u, v) chart: " + why;
  return out;
}

}  // namespace strata
