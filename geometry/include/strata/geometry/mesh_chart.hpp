#pragma once
// (u, v) charts on triangle meshes: per-corner (u, v), linear inside each face, and the
// inverse (u, v) -> (face, barycentric) through a 2-D BVH over the uv triangles.
// Where charts come from and how one is chosen: docs/mesh-charts.md.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/types.hpp"

namespace strata {

class MeshAtlas;
namespace detail {
struct CheckedChart;  // geometry/src/charts/mesh_chart.cpp
struct ChartOrNone;   // geometry/src/charts/disk_maps.hpp
}

/// Where a mesh's (u, v) chart comes from. automatic: texture, else radial, else parameterization,
/// else an atlas of several charts (MeshAtlas), else none.
/// automatic_atlas ("auto-atlas"): automatic without the disk parameterisation, so a closed
/// genus-0 mesh without texture or radial chart gets an atlas of low-distortion charts (what
/// `strata plan --chart auto` uses: docs/planner.md, "Atlases").
enum class ChartSource { automatic, texture, radial, parameterization, atlas, none, spherical, automatic_atlas };

/// "auto", "auto-atlas", "texture", "radial", "spherical", "parameterization", "atlas", "none" -> ChartSource; throws strata::Error otherwise.
ChartSource parse_chart_source(const std::string& name);
/// The name parse_chart_source accepts.
const char* chart_source_name(ChartSource source);

/// A mesh point found from (u, v).
struct ChartLocation {
  int face = -1;                    ///< face whose uv triangle holds (u, v)
  Vec3 barycentric = Vec3::Zero();  ///< barycentric coordinates in that face
  double uv_distance = 0;           ///< 0 inside the covered domain; > 0 if (u, v) was clamped to the nearest uv triangle
};

/// What the bijectivity check found in a set of uv triangles.
struct ChartCheck {
  std::size_t degenerate = 0;          ///< uv triangles of (numerically) zero area
  std::size_t flipped = 0;             ///< uv triangles oriented against the chart's orientation
  std::size_t overlapping_pairs = 0;   ///< pairs of uv triangles whose interiors overlap
  int first_bad_face = -1, second_bad_face = -1;  ///< an example of the problem (face indices)
  bool ok() const { return degenerate == 0 && flipped == 0 && overlapping_pairs == 0; }
  /// One line: "3 flipped uv triangles (e.g. face 17), 1 overlapping pair (e.g. faces 4 and 9)".
  std::string summary() const;
};

class MeshChart {
 public:
  /// Chart from corner (u, v) (corner_uv[f][k] belongs to corner k of face f) and its domain.
  /// Checks bijectivity; throws strata::Error naming `label` and what is wrong otherwise.
  MeshChart(std::vector<std::array<Vec2, 3>> corner_uv, const ChartDomain& domain, const std::string& label);
  /// Chart from mesh.corner_uv and mesh.uv_domain; throws strata::Error if the mesh has none or it is not bijective.
  explicit MeshChart(const TriangleMesh& mesh, const std::string& label = "mesh");
  ~MeshChart();
  MeshChart(MeshChart&&) noexcept;
  MeshChart& operator=(MeshChart&&) noexcept;
  MeshChart(const MeshChart&) = delete;
  MeshChart& operator=(const MeshChart&) = delete;

  /// The chart's domain (latitude/longitude for radial charts, [0, 1]^2 for disk parameterisations).
  const ChartDomain& domain() const;
  /// Number of faces (uv triangles).
  std::size_t faces() const;
  /// Per-corner (u, v) as given (seam corners unwrapped: v may leave the periodic range).
  const std::vector<std::array<Vec2, 3>>& corner_uv() const;
  /// +1 if the uv triangles of outward (counter-clockwise) faces are counter-clockwise in the (u, v) plane, else -1.
  int orientation() const;
  /// Area of the (u, v) plane covered by the uv triangles (below the domain area where pole caps or a disk border leave gaps).
  double covered_area() const;

  /// (u, v) of a face point by linear interpolation of the corners; periodic v brought into (v_min, v_max].
  Vec2 uv(int face, const Vec3& barycentric) const;
  /// Face and barycentric coordinates of (u, v). Inside the covered domain uv(locate(u, v)) == (u, v) to 1e-12;
  /// elsewhere (pole caps, gaps, outside) the nearest point of the nearest uv triangle (uv_distance > 0).
  /// Periodic v is tried as v, v - period and v + period. No domain check: see normalize_coords.
  ChartLocation locate(double u, double v) const;

  /// Checks a set of uv triangles for degenerate, flipped and overlapping triangles (periodic v respected).
  static ChartCheck check(const std::vector<std::array<Vec2, 3>>& corner_uv, const ChartDomain& domain);

  /// The chart if `corner_uv` passes check() (`found` says what the check found either way): a
  /// caller that must check anyway keeps the chart instead of checking it again in the constructor.
  static std::optional<MeshChart> if_bijective(std::vector<std::array<Vec2, 3>> corner_uv, const ChartDomain& domain,
                                               ChartCheck& found);

 private:
  struct Impl;
  // Builds a chart from corners that this build of strata checked before (the chart cache).
  friend struct detail::CheckedChart;
  friend struct detail::ChartOrNone;
  explicit MeshChart(std::unique_ptr<Impl> checked);
  // any_overlap: the overlap pass stops at the first overlapping pair (found then says only that
  // some pair overlaps).
  static std::optional<MeshChart> if_bijective(std::vector<std::array<Vec2, 3>> corner_uv, const ChartDomain& domain,
                                               ChartCheck& found, bool any_overlap);
  std::unique_ptr<Impl> impl_;
};

/// Outcome of trying to build one kind of chart: corner (u, v) and domain, or the reason it does not exist.
struct ChartAttempt {
  bool ok = false;
  std::vector<std::array<Vec2, 3>> corner_uv;
  ChartDomain domain;
  std::string reason;        ///< why there is no chart of this kind (empty if ok)
  Vec3 centre = Vec3::Zero();///< radial charts: the centre the directions are taken from
  /// Disk parameterisations: the chart itself, checked while choosing between methods (if ok).
  std::optional<MeshChart> chart;
};

/// Volume centroid of a closed mesh (the radial chart's centre).
Vec3 volume_centroid(const TriangleMesh& mesh);

/// Radial chart: u latitude, v longitude (docs/conventions.md) of the direction from the volume centroid.
/// Succeeds only for a closed mesh that is star-shaped from the centroid: every face plane has the centre
/// strictly on its inner side (exact predicate) and every ray from the centre through a vertex meets the
/// mesh once (Embree). Seam faces are unwrapped; pole faces are mapped as docs/mesh-charts.md describes.
ChartAttempt radial_chart(const TriangleMesh& mesh, const MeshReport& report);
/// Latitude/longitude of a spherical embedding (closed, manifold, genus 0, one component): the
/// mesh minus one face mapped into the plane (mean value), inverse stereographic projection,
/// Moebius centring (docs/mesh-charts.md, "Spherical charts"). Not checked for bijectivity here.
ChartAttempt spherical_chart(const TriangleMesh& mesh, const MeshReport& report);

/// Disk parameterisation of a closed, manifold genus-0 mesh (CGAL Surface_mesh_parameterization on a
/// seam-cut mesh, mean-value coordinates onto a circle, Tutte barycentric mapping as fallback); domain [0, 1]^2.
ChartAttempt parameterization_chart(const TriangleMesh& mesh, const MeshReport& report);

/// The chart a mesh gets for a requested source, or why it gets none.
struct ChartChoice {
  std::optional<MeshChart> chart;            ///< the one chart (texture, radial, parameterization)
  std::shared_ptr<const MeshAtlas> atlas;    ///< or the atlas (source atlas); both empty: no chart
  ChartSource source = ChartSource::none;    ///< the source actually used
  std::string reason;                        ///< without chart: what is wrong and what to supply
};

/// Builds the chart for `request` (ChartSource::automatic: texture, radial, parameterization, atlas, in that order;
/// automatic_atlas: texture, radial, atlas).
/// An explicit source that cannot be built throws strata::Error with the reason; automatic falls back to
/// no chart and stores a reason such as "elephant.off: genus 3 mesh has no (u, v) chart; supply ...".
/// A disk parameterisation is read from `cache_folder` when an earlier run stored this mesh's there
/// (and stored after it is computed); empty: no cache.
ChartChoice choose_chart(const TriangleMesh& mesh, const MeshReport& report, ChartSource request,
                         const std::string& label, const std::string& cache_folder = "");

}  // namespace strata
