#include "strata/planner/object_scaling.hpp"

#include <cmath>
#include <sstream>

#include "strata/geometry/error.hpp"

namespace strata {

ScaledObject::ScaledObject(std::unique_ptr<Object> inner, double scale, const Vec3& center)
    : inner_(std::move(inner)), scale_(scale), center_(center) {
  require(inner_ != nullptr, "ScaledObject needs an object");
  require(std::isfinite(scale) && scale > 0, "object scale must be a finite number > 0");
  require(center.allFinite(), "object centre must be finite");
}

std::string ScaledObject::name() const {
  std::ostringstream s;
  s << inner_->name() << " scaled by " << scale_;
  return s.str();
}

Box3 ScaledObject::bounds() const {
  const Box3 b = inner_->bounds();
  return {scale_ * (b.lo - center_), scale_ * (b.hi - center_)};
}

bool ScaledObject::has_chart() const { return inner_->has_chart(); }
ChartDomain ScaledObject::domain() const { return inner_->domain(); }

namespace {

Projection scaled(Projection p, double s, const Vec3& center) {
  p.coords.z *= s;
  p.point = s * (p.point - center);
  return p;
}

}  // namespace

Projection ScaledObject::project(const Vec3& p, ProjectionMode mode) const {
  return scaled(inner_->project(center_ + p / scale_, mode), scale_, center_);
}

Projection ScaledObject::project_near(const Vec3& p, const Projection& previous, ProjectionMode mode) const {
  Projection prev = previous;  // back to the inner object's units
  prev.coords.z /= scale_;
  prev.point = center_ + previous.point / scale_;
  return scaled(inner_->project_near(center_ + p / scale_, prev, mode), scale_, center_);
}

void ScaledObject::project_each(std::span<const Vec3> points, ProjectionMode mode, const ProjectionSink& sink) const {
  std::vector<Vec3> inner_points;
  inner_points.reserve(points.size());
  for (const Vec3& p : points) inner_points.push_back(center_ + p / scale_);
  inner_->project_each(inner_points, mode, [&](std::size_t i, const Projection& p) { sink(i, scaled(p, scale_, center_)); });
}

Lifted ScaledObject::lift(const SurfaceCoords& coords, ProjectionMode mode) const {
  SurfaceCoords c = coords;
  c.z /= scale_;
  Lifted l = inner_->lift(c, mode);  // uv_distance is in chart units: unscaled
  l.point = scale_ * (l.point - center_);
  l.surface_point = scale_ * (l.surface_point - center_);
  return l;
}

Reach ScaledObject::reach(ProjectionMode mode) const {
  const Reach r = inner_->reach(mode);
  return {r.inside * scale_, r.outside * scale_};
}

double egg_fit_scale(const Object& object) {
  static const double egg_diagonal = make_object("egg")->bounds().diagonal();
  const double d = object.bounds().diagonal();
  require(std::isfinite(d) && d > 0, "object '" + object.name() + "' has empty or infinite bounds; cannot scale it");
  return egg_diagonal / d;
}

std::unique_ptr<Object> fit_to_egg(std::unique_ptr<Object> object) {
  require(object != nullptr, "fit_to_egg needs an object");
  const double s = egg_fit_scale(*object);
  const Vec3 c = object->bounds().center();
  return std::make_unique<ScaledObject>(std::move(object), s, c);
}

}  // namespace strata
