#pragma once
// What each libFuzzer target does with one input, shared by the fuzzers (tests/fuzz/targets,
// built by scripts/fuzz.sh with clang's -fsanitize=fuzzer) and by the regression test that
// replays the inputs kept under tests/fuzz/regressions/<target>/ in the normal suite.
// Every parser a user can feed must either succeed or throw strata::Error: any other exception,
// a crash, a sanitizer report or a huge allocation is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/mesh_projector.hpp"
#include "strata/geometry/object.hpp"
#include "strata/geometry/point_io.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/plan_request.hpp"

namespace strata::fuzz {

/// load_mesh reads files (the extension picks the reader), so the input goes to a file first.
inline void mesh_file(const std::uint8_t* data, std::size_t size, const char* ext) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("strata-fuzz-" + std::to_string(::getpid()) + ext)).string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const TriangleMesh mesh = load_mesh(path);
    validate_mesh(mesh);
    if (mesh.faces.size() <= 2000) {  // small meshes also go through the projector (Embree build, queries)
      const MeshProjector projector(mesh);
      projector.closest(Vec3(0.1, 0.2, 0.3));
      projector.closest(projector.bounds().hi + Vec3(1, 1, 1));
    }
  } catch (const Error&) {
  }
}

inline void point_csv(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    read_triples(in, "fuzz.csv");
  } catch (const Error&) {
  }
}

inline void hand_json(const std::uint8_t* data, std::size_t size) {
  try {
    parse_hand(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const Error&) {
  }
}

/// The command line's values: --object SPEC and --chart (analytic objects only: a SPEC that
/// names a file would read arbitrary files), and plan request numbers as --axis, --angle,
/// --translate parse them (one CSV row each; lines of the input: spec, chart, axis, angle,
/// translate).
inline void cli_values(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string spec, chart, axis, angle, translate;
  std::getline(in, spec);
  std::getline(in, chart);
  std::getline(in, axis);
  std::getline(in, angle);
  std::getline(in, translate);
  try {
    if (spec.find('/') == std::string::npos && spec.find('.') == std::string::npos) {
      const auto object = make_object(spec, chart.empty() ? "auto" : chart);
      object->project(Vec3(0.3, 0.2, 0.1), ProjectionMode::closest);
    }
  } catch (const Error&) {
  }
  try {
    PlanRequest r;
    const auto row = [](const std::string& text) {
      std::istringstream s(text);
      const auto rows = read_triples(s, "value");
      return rows.empty() ? Vec3::Zero() : rows.front();
    };
    r.axis = row(axis);
    std::istringstream a(angle + " 0 0");
    const auto rows = read_triples(a, "angle");
    r.angle = rows.empty() ? 0 : rows.front().x();
    r.translation = row(translate);
    validate_request(r);
  } catch (const Error&) {
  }
}

}  // namespace strata::fuzz
