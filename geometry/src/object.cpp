#include "strata/geometry/object.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "strata/geometry/error.hpp"

namespace strata {

void Object::project_each(std::span<const Vec3> points, ProjectionMode mode, const ProjectionSink& sink) const {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) sink(i, project(points[i], mode));
                    });
}

std::vector<Projection> Object::project_all(const std::vector<Vec3>& points, ProjectionMode mode) const {
  std::vector<Projection> out(points.size());
  project_each(points, mode, [&](std::size_t i, const Projection& p) { out[i] = p; });
  return out;
}

void check_chart_id(const Object& object, int chart) {
  const int n = object.chart_count();
  if (chart >= 0 && chart < n) return;
  throw Error(object.name() + ": chart " + std::to_string(chart) + " does not exist; " +
              (n == 0 ? std::string("the object has no (u, v) chart")
                      : n == 1 ? std::string("the object has one chart, id 0")
                               : "the object's chart ids are 0 to " + std::to_string(n - 1)));
}

ChartDomain Object::chart_domain(int chart) const {
  check_chart_id(*this, chart);
  return domain();
}

std::vector<int> Object::charts_at(const SurfaceCoords& coords) const {
  check_chart_id(*this, coords.chart);
  normalize_coords(chart_domain(coords.chart), coords);  // throws for (u, v) outside the domain
  return {coords.chart};
}

SurfaceCoords Object::convert(const SurfaceCoords& coords, int to) const {
  check_chart_id(*this, coords.chart);
  check_chart_id(*this, to);
  const SurfaceCoords c = normalize_coords(chart_domain(coords.chart), coords);
  if (to != c.chart)
    throw Error(name() + ": the point is in chart " + std::to_string(c.chart) + ", not in chart " + std::to_string(to));
  return c;
}

std::string uv_text(const SurfaceCoords& c) {
  std::ostringstream m;
  m.precision(17);
  m << "(u, v) = (" << c.u << ", " << c.v << ")";
  return m.str();
}

std::string outside_chart_image(const SurfaceCoords& c) {
  return uv_text(c) + " is outside the part of chart " + std::to_string(c.chart) + "'s domain that the chart covers";
}

SurfaceCoords normalize_coords(const ChartDomain& d, SurfaceCoords c) {
  auto fail = [](const char* name, double value, double lo, double hi) {
    std::ostringstream msg;
    msg.precision(17);
    msg << name << " = " << value << " is outside the chart domain [" << lo << ", " << hi << "]";
    throw Error(msg.str());
  };
  if (!std::isfinite(c.u) || !std::isfinite(c.v) || !std::isfinite(c.z))
    throw Error("surface coordinates must be finite numbers");
  // A few ulps of slack so that values printed with %.17g and read back stay inside.
  const double eps_u = 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(d.u_max - d.u_min));
  if (c.u < d.u_min - eps_u || c.u > d.u_max + eps_u) fail("u", c.u, d.u_min, d.u_max);
  c.u = std::clamp(c.u, d.u_min, d.u_max);
  if (d.v_periodic) {
    const double period = d.v_max - d.v_min;
    double v = std::fmod(c.v - d.v_min, period);
    if (v <= 0) v += period;  // into (v_min, v_max]
    c.v = d.v_min + v;
  } else {
    const double eps_v = 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(d.v_max - d.v_min));
    if (c.v < d.v_min - eps_v || c.v > d.v_max + eps_v) fail("v", c.v, d.v_min, d.v_max);
    c.v = std::clamp(c.v, d.v_min, d.v_max);
  }
  return c;
}

}  // namespace strata
