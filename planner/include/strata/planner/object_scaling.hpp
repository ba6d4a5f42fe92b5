#pragma once
// Scaling an object to the hand: the default hand is built around the paper's egg
// (3 units tall, about 2.1 wide), so any object can be brought to the egg's size.
#include <memory>

#include "strata/geometry/object.hpp"

namespace strata {

/// An object seen through x' = scale * (x - center): projection, lift, bounds and reach
/// scaled accordingly; the (u, v) chart is unchanged.
class ScaledObject : public Object {
 public:
  /// Takes ownership of inner; scale must be finite and > 0, center finite.
  ScaledObject(std::unique_ptr<Object> inner, double scale, const Vec3& center = Vec3::Zero());

  std::string name() const override;
  Box3 bounds() const override;
  bool has_chart() const override;
  ChartDomain domain() const override;
  int chart_count() const override { return inner_->chart_count(); }
  ChartDomain chart_domain(int chart) const override { return inner_->chart_domain(chart); }
  std::vector<int> charts_at(const SurfaceCoords& coords) const override { return inner_->charts_at(coords); }
  /// (z is kept as it is, so no scaling is involved.)
  SurfaceCoords convert(const SurfaceCoords& coords, int to) const override { return inner_->convert(coords, to); }
  Projection project(const Vec3& p, ProjectionMode mode = ProjectionMode::closest) const override;
  Projection project_near(const Vec3& p, const Projection& previous,
                          ProjectionMode mode = ProjectionMode::closest) const override;
  /// The inner object's batch path (e.g. MeshObject's tree batch), scaled.
  void project_each(std::span<const Vec3> points, ProjectionMode mode, const ProjectionSink& sink) const override;
  Lifted lift(const SurfaceCoords& coords, ProjectionMode mode = ProjectionMode::closest) const override;
  Reach reach(ProjectionMode mode = ProjectionMode::closest) const override;
  /// A positive scaling and a translation keep a convex solid convex.
  bool convex() const override { return inner_->convex(); }

  double scale() const { return scale_; }
  const Vec3& center() const { return center_; }
  const Object& inner() const { return *inner_; }

 private:
  std::unique_ptr<Object> inner_;
  double scale_;
  Vec3 center_;
};

/// Scale that gives the object's bounding box the diagonal of the egg's (eq. 1).
double egg_fit_scale(const Object& object);

/// The object centred on its bounding-box centre and scaled by egg_fit_scale.
std::unique_ptr<Object> fit_to_egg(std::unique_ptr<Object> object);

}  // namespace strata
