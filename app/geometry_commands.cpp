// strata project / strata lift: tables of points in, tables of (u, v, z) out, and back.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "output.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/object.hpp"
#include "strata/geometry/object_batch.hpp"
#include "strata/geometry/point_io.hpp"

namespace strata::app {
namespace {

struct GeometryOptions {
  std::string object, input, out = "-", mode = "closest", chart = "auto";
};

// Reads the table at `path` ("-": standard input) with read_triples or read_coords.
template <typename Reader>
auto read_input(const std::string& path, Reader read) {
  if (path == "-") return read(std::cin, "<stdin>");
  std::ifstream in(path);
  if (!in) throw Error("cannot open " + path + ": " + std::strerror(errno));
  return read(in, path);
}

void add_common(CLI::App& cmd, GeometryOptions& o, const char* input_flag, const char* input_help) {
  cmd.add_option("--object", o.object, "egg | sphere[:R] | ellipsoid:A,B,C | peanut | mesh file (OFF, OBJ, PLY, STL)")->required();
  cmd.add_option(input_flag, o.input, input_help)->required();
  cmd.add_option("--out", o.out, "output CSV file, - for standard output")->capture_default_str();
  cmd.add_option("--mode", o.mode, "closest | smooth")->capture_default_str();
  cmd.add_option("--chart", o.chart,
                 "where a mesh's (u, v) come from: auto | texture | radial | parameterization | none "
                 "(none: closest mode with u, v left empty, no chart to build)")
      ->capture_default_str();
}

}  // namespace

void add_project_command(CLI::App& app) {
  auto o = std::make_shared<GeometryOptions>();
  CLI::App* cmd = app.add_subcommand("project", "project points onto an object: (u, v, z), foot point, normal, face");
  add_common(*cmd, *o, "--points", "points file (x y z per line), - for standard input");
  cmd->callback([o] {
    const ProjectionMode mode = parse_projection_mode(o->mode);
    const std::vector<Vec3> points = read_input(o->input, read_triples);  // all input is checked before any work
    const std::unique_ptr<Object> object = make_object(o->object, o->chart);
    const std::vector<Projection> rows = object->project_all(points, mode);
    write_atomically(o->out, [&](std::ostream& out) { write_projection_csv(out, rows); });
  });
}

void add_lift_command(CLI::App& app) {
  auto o = std::make_shared<GeometryOptions>();
  CLI::App* cmd = app.add_subcommand("lift", "lift (u, v, z) coordinates to points above the surface");
  add_common(*cmd, *o, "--coords", "coordinates file (u v z [chart] per line, chart default 0), - for standard input");
  cmd->callback([o] {
    const ProjectionMode mode = parse_projection_mode(o->mode);
    const std::vector<SurfaceCoords> coords = read_input(o->input, read_coords);
    const std::unique_ptr<Object> object = make_object(o->object, o->chart);
    const std::vector<Lifted> rows = lift_all(*object, coords, mode, o->input);
    write_atomically(o->out, [&](std::ostream& out) { write_lift_csv(out, rows); });
  });
}

}  // namespace strata::app
