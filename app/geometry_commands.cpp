// strata project / strata lift: tables of points in, tables of (u, v, z) out, and back.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>

#include "cache_folder.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/object.hpp"
#include "strata/geometry/object_batch.hpp"
#include "strata/geometry/point_stream.hpp"

namespace strata::app {
namespace {

struct GeometryOptions {
  std::string object, input, out = "-", mode = "closest", chart = "auto";
  std::size_t chunk_lines = StreamOptions{}.chunk_lines;
};

// The table at `path` ("-": standard input), opened before the object is built so that a
// missing file is reported at once, not after seconds of mesh setup.
class InputTable {
 public:
  explicit InputTable(const std::string& path) : name_(path == "-" ? "<stdin>" : path) {
    if (path == "-") return;
    file_.open(path, std::ios::binary);
    if (!file_) throw Error("cannot open " + path + ": " + std::strerror(errno));
  }
  std::istream& stream() { return file_.is_open() ? file_ : std::cin; }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::ifstream file_;
};

// Streams the input table through `answer` (project_table or lift_table) into --out.
template <typename Answer>
void stream_table(const GeometryOptions& o, const char* command, Answer answer) {
  const ProjectionMode mode = parse_projection_mode(o.mode);
  InputTable input(o.input);
  const std::unique_ptr<Object> object = make_object(o.object, o.chart, chart_cache_folder());
  TerminalProgress progress(command);
  StreamOptions options;
  options.chunk_lines = o.chunk_lines;
  options.progress = [&](long long rows) { progress.update(rows); };
  write_atomically(o.out, [&](std::ostream& out) { answer(*object, mode, input.stream(), input.name(), out, options); });
}

void add_common(CLI::App& cmd, GeometryOptions& o, const char* input_flag, const char* input_help) {
  cmd.add_option("--object", o.object, "egg | sphere[:R] | ellipsoid:A,B,C | peanut | mesh file (OFF, OBJ, PLY, STL)")->required();
  cmd.add_option(input_flag, o.input, input_help)->required();
  cmd.add_option("--out", o.out, "output CSV file, - for standard output")->capture_default_str();
  cmd.add_option("--mode", o.mode, "closest | smooth")->capture_default_str();
  cmd.add_option("--chart", o.chart,
                 "where a mesh's (u, v) come from: auto | texture | radial | spherical | parameterization | atlas | none "
                 "(none: closest mode with u, v left empty, no chart to build)")
      ->capture_default_str();
  // For tests of the streaming (several chunks on a small table); not part of the interface.
  cmd.add_option("--chunk-lines", o.chunk_lines, "lines read per chunk")->check(CLI::PositiveNumber)->group("");
}

}  // namespace

void add_project_command(CLI::App& app) {
  auto o = std::make_shared<GeometryOptions>();
  CLI::App* cmd = app.add_subcommand("project", "project points onto an object: (u, v, z), foot point, normal, face");
  add_common(*cmd, *o, "--points", "points file (x y z per line), - for standard input");
  cmd->callback([o] { stream_table(*o, "strata project", project_table); });
}

void add_lift_command(CLI::App& app) {
  auto o = std::make_shared<GeometryOptions>();
  CLI::App* cmd = app.add_subcommand("lift", "lift (u, v, z) coordinates to points above the surface");
  add_common(*cmd, *o, "--coords", "coordinates file (u v z [chart] per line, chart default 0), - for standard input");
  cmd->callback([o] { stream_table(*o, "strata lift", lift_table); });
}

}  // namespace strata::app
