// strata demo: projects a built-in sample of fingertip positions onto the paper's egg
// and onto a real mesh, and prints the (u, v, z) table.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/object.hpp"
#include "strata/geometry/point_io.hpp"

#ifndef STRATA_DEFAULT_MESH
#define STRATA_DEFAULT_MESH ""
#endif

namespace strata::app {
namespace {

void print_table(const Object& object, const std::vector<Vec3>& points) {
  std::printf("%s\n", object.name().c_str());
  std::printf("  %-28s %10s %10s %10s %7s\n", "fingertip (object frame)", "u", "v", "z", "face");
  for (const Vec3& p : points) {
    const Projection pr = object.project(p);
    char u[16] = "-", v[16] = "-";
    if (pr.has_uv) {
      std::snprintf(u, sizeof u, "%10.6f", pr.coords.u);
      std::snprintf(v, sizeof v, "%10.6f", pr.coords.v);
    }
    std::printf("  (%8.4f, %8.4f, %8.4f) %10s %10s %10.6f %7d\n", p.x(), p.y(), p.z(), u, v, pr.coords.z, pr.face);
  }
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto mesh = std::make_shared<std::string>(STRATA_DEFAULT_MESH);
  CLI::App* cmd = app.add_subcommand("demo", "project a built-in sample onto the egg and a real mesh");
  cmd->add_option("--mesh", *mesh, "mesh file to project onto as well")->capture_default_str();
  cmd->callback([mesh] {
    // Fingertips around the egg: the paper's four-finger grasp region, above, inside and far.
    const std::vector<Vec3> sample = {{1.3, 0.0, 0.0}, {0.0, 1.2, 0.3}, {-1.1, -0.2, 0.5}, {0.2, -1.4, -0.4},
                                      {0.0, 0.0, 2.0}, {0.3, 0.2, 0.1},  {2.5, 2.5, 2.5}};
    const auto egg = make_object("egg");
    print_table(*egg, sample);
    if (mesh->empty()) return;
    if (!std::filesystem::exists(*mesh)) throw Error("demo mesh " + *mesh + " not found (pass --mesh FILE)");
    const auto object = make_object(*mesh);
    // The same directions, scaled to the mesh's size around its centre.
    const Box3 box = object->bounds();
    std::vector<Vec3> scaled;
    for (const Vec3& p : sample) scaled.push_back(box.center() + p * (0.25 * box.diagonal()));
    print_table(*object, scaled);
  });
}

}  // namespace strata::app
