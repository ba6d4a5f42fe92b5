// What a user would write instead of `strata project`: Embree's closest_point tutorial as a
// command-line tool. Reads an OFF triangle mesh and a CSV of points (x,y,z, one header line),
// writes "face,distance" per point: rtcPointQuery from an infinite radius with the textbook
// callback, float precision, queries on all cores (TBB). The baseline of benchmarks/cli_throughput.sh.
#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "support/closest_point_triangle.hpp"

using V3 = Eigen::Vector3f;
struct Mesh { std::vector<V3> v; std::vector<unsigned> f; };
struct Hit { const Mesh* mesh; unsigned face = 0; };

static bool closest_callback(RTCPointQueryFunctionArguments* a) {
  auto* hit = static_cast<Hit*>(a->userPtr);
  const unsigned* t = &hit->mesh->f[3 * a->primID];
  const V3 q(a->query->x, a->query->y, a->query->z);
  const float d = (q - strata::bench::closest_point_triangle<float>(q, hit->mesh->v[t[0]], hit->mesh->v[t[1]],
                                                                    hit->mesh->v[t[2]])).norm();
  if (d >= a->query->radius) return false;
  a->query->radius = d;
  hit->face = a->primID;
  return true;
}

int main(int argc, char** argv) {
  if (argc != 4) return std::fprintf(stderr, "usage: %s MESH.off POINTS.csv OUT.csv\n", argv[0]), 2;
  std::ifstream off(argv[1]);
  std::string magic;
  std::size_t nv, nf, ne;
  off >> magic >> nv >> nf >> ne;
  Mesh mesh;
  mesh.v.resize(nv + 1);  // one spare: Embree reads 16 bytes at the last vertex
  for (std::size_t i = 0; i < nv; ++i) off >> mesh.v[i].x() >> mesh.v[i].y() >> mesh.v[i].z();
  for (std::size_t i = 0, n; i < nf && off >> n; ++i)
    for (int k = 0; k < 3; ++k) mesh.f.push_back(0), off >> mesh.f.back();
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene scene = rtcNewScene(device);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.v.data(), 0, sizeof(V3), nv);
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.f.data(), 0, 12, nf);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcCommitScene(scene);

  std::FILE* in = std::fopen(argv[2], "r");
  char line[256];
  std::vector<V3> points;
  for (float x, y, z; std::fgets(line, sizeof line, in);)
    if (std::sscanf(line, "%f,%f,%f", &x, &y, &z) == 3) points.emplace_back(x, y, z);  // skips the header
  std::vector<Hit> hits(points.size(), Hit{&mesh});
  std::vector<float> distance(points.size());
  tbb::parallel_for(std::size_t{0}, points.size(), [&](std::size_t i) {
    RTCPointQuery q{points[i].x(), points[i].y(), points[i].z(), 0.f, std::numeric_limits<float>::infinity()};
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(scene, &q, &context, closest_callback, &hits[i]);
    distance[i] = q.radius;
  });
  std::FILE* out = std::fopen(argv[3], "w");
  std::fprintf(out, "face,distance\n");
  for (std::size_t i = 0; i < points.size(); ++i) std::fprintf(out, "%u,%.9g\n", hits[i].face, distance[i]);
  std::fclose(out);
}
