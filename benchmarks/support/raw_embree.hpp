#pragma once
// Raw Embree 3 closest point, as a user would write it from Embree's closest_point
// tutorial: one float triangle geometry, rtcPointQuery started with an infinite
// radius, and the textbook closest-point-on-triangle callback that shrinks the radius.
#include <embree3/rtcore.h>

#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "support/closest_point_triangle.hpp"

namespace strata::bench {

class RawEmbree {
 public:
  struct Hit {
    Eigen::Vector3f point = Eigen::Vector3f::Zero();
    unsigned face = RTC_INVALID_GEOMETRY_ID;
  };

  /// Builds the scene from a strata mesh (default build quality as in the tutorial, or `quality`).
  explicit RawEmbree(const TriangleMesh& mesh, RTCBuildQuality quality = RTC_BUILD_QUALITY_MEDIUM) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("rtcNewDevice failed");
    scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene_, quality);
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices.size()));
    auto* f = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.faces.size()));
    vertices_.reserve(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Eigen::Vector3f x = mesh.vertices[i].cast<float>();
      vertices_.push_back(x);
      for (int k = 0; k < 3; ++k) v[3 * i + k] = x[k];
    }
    faces_.reserve(mesh.faces.size());
    for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
      faces_.push_back({unsigned(mesh.faces[i][0]), unsigned(mesh.faces[i][1]), unsigned(mesh.faces[i][2])});
      for (int k = 0; k < 3; ++k) f[3 * i + k] = faces_.back()[k];
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene_);
  }
  ~RawEmbree() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  RawEmbree(const RawEmbree&) = delete;
  RawEmbree& operator=(const RawEmbree&) = delete;

  /// Closest point to p (float precision), infinite initial radius.
  Hit closest(const Eigen::Vector3d& p) const {
    Result r{this, {}};
    RTCPointQuery query;
    query.x = float(p.x());
    query.y = float(p.y());
    query.z = float(p.z());
    query.radius = std::numeric_limits<float>::infinity();
    query.time = 0.f;
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(scene_, &query, &context, &RawEmbree::callback, &r);
    return r.hit;
  }

 private:
  struct Result {
    const RawEmbree* self;
    Hit hit;
  };

  // The tutorial's closestPointFunc: returns true when it shrank the query radius.
  static bool callback(RTCPointQueryFunctionArguments* args) {
    auto* r = static_cast<Result*>(args->userPtr);
    const auto& t = r->self->faces_[args->primID];
    const auto& V = r->self->vertices_;
    const Eigen::Vector3f q(args->query->x, args->query->y, args->query->z);
    const Eigen::Vector3f c = closest_point_triangle<float>(q, V[t[0]], V[t[1]], V[t[2]]);
    const float d = (q - c).norm();
    if (d < args->query->radius) {
      args->query->radius = d;
      r->hit.point = c;
      r->hit.face = args->primID;
      return true;
    }
    return false;
  }

  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<Eigen::Vector3f> vertices_;
  std::vector<std::array<unsigned, 3>> faces_;
};

}  // namespace strata::bench
