// The FCPW side of bench_projection's comparison rows (see support/fcpw_scene.hpp). Built only
// with -DSTRATA_FCPW_DIR=<headers of FCPW and its vendored Enoki> (benchmarks/fetch-fcpw.sh).
#include "support/fcpw_scene.hpp"

#include <fcpw/fcpw.h>

#include <string>
#include <vector>

#define STRATA_STR2(x) #x
#define STRATA_STR(x) STRATA_STR2(x)

namespace strata::bench {

struct FcpwScene::Impl {
  fcpw::Scene<3> scene;
};

FcpwScene::FcpwScene(const double* vertices, std::size_t vertex_count, const int* faces, std::size_t face_count,
                     bool normals)
    : impl_(std::make_unique<Impl>()) {
  std::vector<fcpw::Vector3> positions(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i)
    positions[i] = fcpw::Vector3(float(vertices[3 * i]), float(vertices[3 * i + 1]), float(vertices[3 * i + 2]));
  std::vector<fcpw::Vector3i> indices(face_count);
  for (std::size_t f = 0; f < face_count; ++f) indices[f] = fcpw::Vector3i(faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]);
  fcpw::Scene<3>& scene = impl_->scene;
  scene.setObjectCount(1);
  scene.setObjectVertices(positions, 0);
  scene.setObjectTriangles(indices, 0);
  if (normals) scene.computeObjectNormals(0);
#ifdef FCPW_USE_ENOKI
  constexpr bool vectorize = true;
#else
  constexpr bool vectorize = false;
#endif
  scene.build(fcpw::AggregateType::Bvh_SurfaceArea, vectorize);
}

FcpwScene::~FcpwScene() = default;

FcpwScene::Hit FcpwScene::closest(double x, double y, double z) const {
  fcpw::Interaction<3> i;
  impl_->scene.findClosestPoint(fcpw::Vector3(float(x), float(y), float(z)), i);
  return {{i.p.x(), i.p.y(), i.p.z()}, i.d, i.primitiveIndex};
}

std::string FcpwScene::variant() {
#ifdef FCPW_USE_ENOKI
  return "FCPW MBVH" STRATA_STR(FCPW_MBVH_BRANCHING_FACTOR) " (Enoki, leaves of " STRATA_STR(FCPW_SIMD_WIDTH) ", "
         STRATA_FCPW_FLAGS ")";
#else
  return "FCPW BVH (no Enoki, scalar, " STRATA_FCPW_FLAGS ")";
#endif
}

}  // namespace strata::bench
