#pragma once
// FCPW (rohan-sawhney/fcpw) behind a plain interface, for the optional comparison rows of
// bench_projection (issue #15). The implementation (benchmarks/fcpw/fcpw_scene.cpp) is compiled
// into its own shared library with FCPW's SIMD flags (-march=native by default) and hidden
// symbols, so that neither Enoki nor an AVX build of Eigen's inline code reaches the rest of the
// benchmark, which keeps the project's portable flags. Only this class is exported.
#include <array>
#include <cstddef>
#include <memory>
#include <string>

#include "strata/geometry/mesh.hpp"

#if defined(__GNUC__)
#define STRATA_FCPW_API __attribute__((visibility("default")))
#else
#define STRATA_FCPW_API
#endif

namespace strata::bench {

class STRATA_FCPW_API FcpwScene {
 public:
  struct Hit {
    std::array<float, 3> point{};
    float distance = 0;
    int face = -1;
  };
  /// Builds FCPW's scene: one triangle object, AggregateType::Bvh_SurfaceArea, vectorised (MBVH)
  /// when FCPW was built with Enoki. `normals`: also computeObjectNormals (what FCPW needs for
  /// recordNormal, i.e. a pseudo-normal for the sign), timed as part of the build.
  FcpwScene(const double* vertices, std::size_t vertex_count, const int* faces, std::size_t face_count,
            bool normals = false);
  ~FcpwScene();
  FcpwScene(const FcpwScene&) = delete;
  FcpwScene& operator=(const FcpwScene&) = delete;

  /// findClosestPoint from an infinite radius (FCPW's default), float.
  Hit closest(double x, double y, double z) const;

  /// "FCPW MBVH8 (Enoki, leaves of 8, -march=native)" or the like: what was compiled.
  static std::string variant();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

inline std::unique_ptr<FcpwScene> make_fcpw(const strata::TriangleMesh& mesh, bool normals = false) {
  static_assert(sizeof(strata::Vec3) == 3 * sizeof(double));
  return std::make_unique<FcpwScene>(mesh.vertices.front().data(), mesh.vertices.size(), mesh.faces.front().data(),
                                     mesh.faces.size(), normals);
}

}  // namespace strata::bench
