#include "viewer_data.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_io.hpp"
#include "strata/geometry/object.hpp"
#include "strata/geometry/surface.hpp"
#include "strata/geometry/tessellate.hpp"
#include "strata/kinematics/finger.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/space_chart.hpp"

namespace strata::app {
namespace fs = std::filesystem;
using nlohmann::json;
namespace {

// Four decimals of a length about 1 (the hand is fitted to the egg): far below a pixel, and
// JSON's shortest round-trip form then keeps the file small.
double r4(double v) { return std::round(v * 1e4) / 1e4; }

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw Error("cannot read " + p.string());
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw Error(p.string() + ": not valid JSON (" + e.what() + ")");
  }
}

// trajectory.csv by column name, so added columns do not break the reader.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name, const fs::path& p) const {
    const int c = find(name);
    if (c < 0) throw Error(p.string() + ": no column " + name);
    return c;
  }
  /// The column's index, -1 if there is none (optional columns).
  int find(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  }
};

Csv read_csv(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw Error("cannot read " + p.string());
  Csv csv;
  std::string line, cell;
  if (!std::getline(in, line)) throw Error(p.string() + ": empty");
  for (std::istringstream s(line); std::getline(s, cell, ',');) csv.names.push_back(cell);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    row.reserve(csv.names.size());
    for (const char* c = line.c_str(); *c;) {
      char* end = nullptr;
      row.push_back(std::strtod(c, &end));
      if (end == c) throw Error(p.string() + ": bad number in row " + std::to_string(csv.rows.size() + 2));
      c = *end == ',' ? end + 1 : end;
    }
    if (row.size() != csv.names.size())
      throw Error(p.string() + ": row " + std::to_string(csv.rows.size() + 2) + " has " + std::to_string(row.size()) +
                  " values, the header " + std::to_string(csv.names.size()));
    csv.rows.push_back(std::move(row));
  }
  if (csv.rows.empty()) throw Error(p.string() + ": no samples");
  return csv;
}

// The object's triangles in the object frame: the analytic surface tessellated, or the mesh
// file, with the plan's fit applied (a vertex v sits at scale * (v - center)).
TriangleMesh object_mesh(const json& inputs) {
  const std::string spec = inputs.value("object_spec", "");
  if (spec.empty()) throw Error("plan.json has no inputs.object_spec (made by an older strata? re-run strata plan)");
  TriangleMesh mesh;
  const bool analytic = spec == "egg" || spec == "peanut" || spec.rfind("sphere", 0) == 0 || spec.rfind("ellipsoid", 0) == 0;
  if (analytic) {
    const std::unique_ptr<Object> object = make_object(spec);
    const auto* surface = dynamic_cast<const Surface*>(object.get());
    if (!surface) throw Error("object " + spec + " is not an analytic surface");
    mesh = tessellate(*surface, 48, 96);
  } else {
    mesh = load_mesh(spec);
  }
  const double scale = inputs.contains("fit") ? inputs["fit"].value("scale", 1.0) : 1.0;
  Vec3 center = Vec3::Zero();
  if (inputs.contains("fit") && inputs["fit"].contains("center"))
    for (int k = 0; k < 3; ++k) center[k] = inputs["fit"]["center"][k].get<double>();
  for (Vec3& v : mesh.vertices) v = scale * (v - center);
  return mesh;
}

Hand run_hand(const fs::path& dir, const json& inputs) {
  if (fs::exists(dir / "hand.json")) return load_hand((dir / "hand.json").string());
  // Runs made before plan copied its hand: the default hand is the only one we can know.
  Hand hand = default_hand();
  if (hand.name != inputs.value("hand", ""))
    throw Error((dir / "hand.json").string() + " is missing and the run's hand is not the default one: re-run strata plan");
  return hand;
}

// Each finger's "link_radius" in the hand file, 0 where absent (the page then picks one from the
// scene's size). Read from the JSON itself: Finger has no such member (yet).
std::vector<double> link_radii(const Hand& hand) {
  std::vector<double> r(hand.fingers.size(), 0.0);
  std::ifstream in(hand.source);
  const json doc = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object() || !doc.contains("fingers") || !doc["fingers"].is_array()) return r;
  for (std::size_t i = 0; i < r.size() && i < doc["fingers"].size(); ++i) {
    const json& f = doc["fingers"][i];
    if (f.is_object() && f.contains("link_radius") && f["link_radius"].is_number()) r[i] = f["link_radius"].get<double>();
  }
  return r;
}

json arr3(const Eigen::Vector3d& v) { return {r4(v.x()), r4(v.y()), r4(v.z())}; }

bool object_input(const std::string& input) { return input.rfind("p_", 0) == 0 || input.rfind("phi_", 0) == 0; }

}  // namespace

RunScene load_run_scene(const fs::path& dir, const Object* object, std::size_t max_frames) {
  const json plan = read_json(dir / "plan.json");
  const json& inputs = plan.at("inputs");
  const Csv csv = read_csv(dir / "trajectory.csv");
  const fs::path csv_path = dir / "trajectory.csv";
  const Hand hand = run_hand(dir, inputs);
  const int F = hand.size();
  if (inputs.value("fingers", F) != F) throw Error((dir / "hand.json").string() + " does not have the run's finger count");

  // Columns.
  const int ct = csv.col("t", csv_path);
  int cp[3], cr[9];
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) cp[k] = csv.col(std::string("p_") + axis[k], csv_path);
  const char* rotation[9] = {"r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33"};
  for (int k = 0; k < 9; ++k) cr[k] = csv.col(rotation[k], csv_path);
  struct FingerCols { int u, v, z, contact, tip[3], q[3], chart; };  // chart: -1 on one-chart objects
  std::vector<FingerCols> fc(F);
  for (int i = 0; i < F; ++i) {
    const std::string s = std::to_string(i + 1);
    fc[i].u = csv.col("u_" + s, csv_path), fc[i].v = csv.col("v_" + s, csv_path), fc[i].z = csv.col("z_" + s, csv_path);
    fc[i].contact = csv.col("contact_" + s, csv_path);
    fc[i].chart = csv.find("chart_" + s);
    for (int k = 0; k < 3; ++k) {
      fc[i].tip[k] = csv.col("tip_" + s + "_" + axis[k], csv_path);
      fc[i].q[k] = csv.col("q_" + s + "_" + std::to_string(k + 1), csv_path);
    }
  }
  const std::size_t n = csv.rows.size();
  RunScene scene;
  scene.samples.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    RunSample& s = scene.samples[k];
    s.t = csv.rows[k][ct];
    for (int i = 0; i < F; ++i) s.z.push_back(csv.rows[k][fc[i].z]), s.contact.push_back(csv.rows[k][fc[i].contact] != 0);
  }

  // Segments, with the relocations they belong to: plan.json names each relocation segment's
  // relocation. (Files written before it did: a relocation is the free finger's lift (a z_i
  // flow), its moves and its descent (z_i again); the same finger may relocate twice in a row.)
  json segments = json::array(), relocations = json::array();
  const json& plan_relocations = plan.value("relocations", json::array());
  int current_finger = 0, z_flows = 0, current_id = -1;
  for (const json& s : plan.at("segments")) {
    std::vector<int> contacts = s.at("contacts").get<std::vector<int>>();
    int free_finger = 0;
    if (static_cast<int>(contacts.size()) < F)
      for (int i = 1; i <= F; ++i)
        if (std::find(contacts.begin(), contacts.end(), i) == contacts.end()) free_finger = i;
    const std::string input = s.value("input", "");
    const bool z_flow = free_finger && input == "z_" + std::to_string(free_finger);
    const int id = s.value("relocation", -1);
    const bool next_relocation = s.contains("relocation") ? free_finger && id != current_id
                                                          : free_finger && (free_finger != current_finger || (z_flow && z_flows >= 2));
    current_id = id;
    if (next_relocation) {
      z_flows = 0;
      const std::size_t k = relocations.size();
      const json eps = k < plan_relocations.size() ? plan_relocations[k].value("epsilon", json(nullptr)) : json(nullptr);
      relocations.push_back({{"finger", free_finger}, {"t0", s.at("t0")}, {"t1", s.at("t1")}, {"epsilon", eps}});
    }
    if (free_finger) relocations.back()["t1"] = s.at("t1");
    z_flows += z_flow;
    current_finger = free_finger;
    segments.push_back({{"t0", s.at("t0")}, {"t1", s.at("t1")}, {"input", input}, {"contacts", contacts},
                        {"object_moves", object_input(input)},
                        {"relocation", free_finger ? static_cast<int>(relocations.size()) : 0}});
  }
  if (segments.empty()) throw Error((dir / "plan.json").string() + ": no segments");

  // Decimation: a uniform stride, plus both samples on either side of every segment boundary
  // and of every change of contact, so that the motion between kept samples stays one flow.
  // Half the budget goes to the uniform stride, the rest is for the boundaries.
  const std::size_t uniform = std::max<std::size_t>(1, max_frames / 2);
  const std::size_t stride = (n + uniform - 1) / uniform;
  std::vector<int> seg_of(n);
  for (std::size_t k = 0, j = 0; k < n; ++k) {
    while (j + 1 < segments.size() && scene.samples[k].t > segments[j]["t1"].get<double>() + 1e-12) ++j;
    seg_of[k] = static_cast<int>(j);
  }
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < n; ++k) {
    const bool edge = k == 0 || k + 1 == n || seg_of[k] != seg_of[k - 1] || seg_of[k] != seg_of[k + 1] ||
                      scene.samples[k].contact != scene.samples[k - 1].contact ||
                      scene.samples[k].contact != scene.samples[k + 1].contact;
    if (edge || k % stride == 0) kept.push_back(k);
  }

  json t = json::array(), p = json::array(), q = json::array(), fingers_s = json::array();
  std::vector<json> j2(F, json::array()), j3(F, json::array()), tip(F, json::array());
  Eigen::Quaterniond previous(1, 0, 0, 0);
  for (std::size_t k : kept) {
    const std::vector<double>& row = csv.rows[k];
    t.push_back(row[ct]);
    for (int c = 0; c < 3; ++c) p.push_back(r4(row[cp[c]]));
    Eigen::Matrix3d R;
    for (int c = 0; c < 9; ++c) R(c / 3, c % 3) = row[cr[c]];  // row-major in the file
    Eigen::Quaterniond qk(R);
    qk.normalize();
    if (qk.dot(previous) < 0) qk.coeffs() = -qk.coeffs();  // no flips: slerp takes the short way
    previous = qk;
    for (double c : {qk.x(), qk.y(), qk.z(), qk.w()}) q.push_back(std::round(c * 1e5) / 1e5);
    for (int i = 0; i < F; ++i) {
      const JointVec qi(row[fc[i].q[0]], row[fc[i].q[1]], row[fc[i].q[2]]);
      const FingerFrames frames = joint_frames(hand.fingers[i], qi);
      for (int c = 0; c < 3; ++c) j2[i].push_back(r4(frames.frames[1].translation()[c]));
      for (int c = 0; c < 3; ++c) j3[i].push_back(r4(frames.frames[2].translation()[c]));
      for (int c = 0; c < 3; ++c) tip[i].push_back(r4(row[fc[i].tip[c]]));
    }
  }
  for (int i = 0; i < F; ++i) fingers_s.push_back({{"j2", j2[i]}, {"j3", j3[i]}, {"tip", tip[i]}});

  // Each relocation's span in kept samples and, with the object at hand, the orthogonal
  // projection of the free fingertip on the surface (Fig. 3).
  const std::optional<SpaceChart> space = object ? std::optional<SpaceChart>(*object) : std::nullopt;
  for (json& r : relocations) {
    const double t0 = r["t0"], t1 = r["t1"];
    std::size_t i0 = 0, i1 = 0;
    for (std::size_t j = 0; j < kept.size(); ++j) {
      const double tj = t[j];
      if (tj < t0 - 1e-9) i0 = j + 1;
      if (tj <= t1 + 1e-9) i1 = j;
    }
    i0 = std::min(i0, i1);
    r["i0"] = i0, r["i1"] = i1;
    if (!object) continue;
    const int i = r["finger"].get<int>() - 1;
    json proj = json::array();
    try {
      for (std::size_t j = i0; j <= i1; ++j) {
        const std::vector<double>& row = csv.rows[kept[j]];
        const int chart = fc[i].chart < 0 ? 0 : static_cast<int>(row[fc[i].chart]);
        const Vec3 uvz(row[fc[i].u], row[fc[i].v], row[fc[i].z]);
        // In the space chart (u, v, z) place the fingertip itself; its foot is its closest point.
        const Vec3 foot = chart == kSpaceChart
                              ? object->project(space->point(uvz), ProjectionMode::closest).point
                              : object->lift({uvz.x(), uvz.y(), 0, chart}, ProjectionMode::smooth).surface_point;
        Eigen::Matrix3d R;
        for (int c = 0; c < 9; ++c) R(c / 3, c % 3) = row[cr[c]];
        const Vec3 palm = R * foot + Vec3(row[cp[0]], row[cp[1]], row[cp[2]]);
        for (int c = 0; c < 3; ++c) proj.push_back(r4(palm[c]));
      }
      r["projection"] = proj;
    } catch (const Error&) {
      // A foot outside the chart's domain: the figure simply has no projection.
    }
  }

  // The object and the hand.
  const TriangleMesh mesh = object_mesh(inputs);
  json positions = json::array(), indices = json::array();
  double radius = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const Vec3& v : mesh.vertices) {
    for (int c = 0; c < 3; ++c) positions.push_back(r4(v[c]));
    radius = std::max(radius, v.norm());
    lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  }
  for (const auto& f : mesh.faces)
    for (int c = 0; c < 3; ++c) indices.push_back(f[c]);
  json fingers = json::array();
  const std::vector<double> radii = link_radii(hand);
  for (int i = 0; i < F; ++i) {
    const Finger& f = hand.fingers[i];
    lo = lo.cwiseMin(f.base_position), hi = hi.cwiseMax(f.base_position);
    fingers.push_back({{"name", f.name}, {"base", arr3(f.base_position)}, {"tip_radius", f.tip_radius},
                       {"link_radius", radii[i]}});
  }
  const Eigen::Vector3d center = 0.5 * (lo + hi);
  const json& summary = plan.value("summary", json::object());
  scene.data = {{"object", {{"name", inputs.value("object", "object")}, {"positions", positions}, {"indices", indices},
                            {"radius", radius}}},
                {"fingers", fingers},
                {"samples", {{"t", t}, {"p", p}, {"q", q}, {"fingers", fingers_s}}},
                {"segments", segments},
                {"relocations", relocations},
                {"min_epsilon", summary.value("min_epsilon", json(nullptr))},
                {"scene_center", arr3(center)},
                {"scene_size", 0.5 * (hi - lo).norm()},
                {"floor_z", lo.z() - 0.15 * (hi - lo).norm()},
                {"samples_in_run", n}};
  return scene;
}

}  // namespace strata::app
