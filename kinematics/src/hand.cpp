// Hand files (JSON): strict parsing with messages that name the file, the JSON path and
// what was expected. Format: docs/kinematics.md.
#include "strata/kinematics/hand.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "strata/geometry/error.hpp"

#ifndef STRATA_HAND_INSTALL_DIR
#define STRATA_HAND_INSTALL_DIR ""
#endif
#ifndef STRATA_HAND_SOURCE_DIR
#define STRATA_HAND_SOURCE_DIR ""
#endif

namespace strata {
namespace {

using json = nlohmann::json;
constexpr double kDeg = 3.14159265358979323846 / 180;

// Parsing context: the source name, for messages.
struct Ctx {
  std::string source;
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw Error("hand file " + source + ": " + path + ": " + what);
  }
};

std::string type_name(const json& j) { return j.type_name(); }

// Keys starting with '_' or named "comment" are ignored; any other unknown key is an
// error, so that a typo ("limit_deg") does not silently fall back to a default.
void check_keys(const Ctx& c, const json& obj, const std::string& path,
                std::initializer_list<const char*> allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string& k = it.key();
    if (k.empty() || k[0] == '_' || k == "comment") continue;
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      c.fail(path + "." + k, "unknown key (expected one of: " + list + ")");
    }
  }
}

const json& member(const Ctx& c, const json& obj, const std::string& path, const char* key) {
  if (!obj.contains(key)) c.fail(path, std::string("missing field \"") + key + "\"");
  return obj.at(key);
}

const json& object_at(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_object()) c.fail(path, "expected an object, got " + type_name(j));
  return j;
}

double number(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_number()) c.fail(path, "expected a number, got " + type_name(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) c.fail(path, "expected a finite number");
  return x;
}

Eigen::Vector3d vec3(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3)
    c.fail(path, "expected an array of 3 numbers, got " + (j.is_array() ? "an array of " + std::to_string(j.size()) : type_name(j)));
  return {number(c, j[0], path + "[0]"), number(c, j[1], path + "[1]"), number(c, j[2], path + "[2]")};
}

std::string fmt(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

Eigen::Matrix3d rotation(const Ctx& c, const json& j, const std::string& path) {
  object_at(c, j, path);
  check_keys(c, j, path, {"rpy_deg", "axis", "angle_deg"});
  const bool rpy = j.contains("rpy_deg"), aa = j.contains("axis") || j.contains("angle_deg");
  if (rpy == aa) c.fail(path, "expected either \"rpy_deg\": [roll, pitch, yaw] or \"axis\": [x, y, z] with \"angle_deg\"");
  if (rpy) {
    const Eigen::Vector3d a = vec3(c, j["rpy_deg"], path + ".rpy_deg") * kDeg;
    // R = Rz(yaw) Ry(pitch) Rx(roll): roll about x first, all about fixed palm axes (ROS/URDF).
    return (Eigen::AngleAxisd(a[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a[1], Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(a[0], Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
  const Eigen::Vector3d axis = vec3(c, member(c, j, path, "axis"), path + ".axis");
  const double angle = number(c, member(c, j, path, "angle_deg"), path + ".angle_deg") * kDeg;
  if (!(axis.norm() > 1e-12)) c.fail(path + ".axis", "expected a non-zero axis");
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Finger finger(const Ctx& c, const json& j, const std::string& path, int index) {
  object_at(c, j, path);
  check_keys(c, j, path, {"name", "base", "links", "limits_deg", "home_deg", "tip_radius", "link_radius"});
  Finger f;
  if (j.contains("name")) {
    if (!j["name"].is_string()) c.fail(path + ".name", "expected a string, got " + type_name(j["name"]));
    f.name = j["name"].get<std::string>();
  } else {
    f.name = std::to_string(index + 1);
  }
  const std::string bp = path + ".base";
  const json& base = object_at(c, member(c, j, path, "base"), bp);
  check_keys(c, base, bp, {"position", "rotation"});
  f.base_position = vec3(c, member(c, base, bp, "position"), bp + ".position");
  f.base_rotation = base.contains("rotation") ? rotation(c, base["rotation"], bp + ".rotation")
                                              : Eigen::Matrix3d::Identity();

  const std::string lp = path + ".links";
  const json& links = object_at(c, member(c, j, path, "links"), lp);
  check_keys(c, links, lp, {"l0", "l1", "l2"});
  f.l0 = links.contains("l0") ? number(c, links["l0"], lp + ".l0") : 0.0;
  f.l1 = number(c, member(c, links, lp, "l1"), lp + ".l1");
  f.l2 = number(c, member(c, links, lp, "l2"), lp + ".l2");
  if (f.l0 < 0) c.fail(lp + ".l0", "expected a length >= 0, got " + fmt(f.l0));
  if (f.l1 <= 0) c.fail(lp + ".l1", "expected a length > 0, got " + fmt(f.l1));
  if (f.l2 <= 0) c.fail(lp + ".l2", "expected a length > 0, got " + fmt(f.l2));

  const std::string mp = path + ".limits_deg";
  const json& lim = member(c, j, path, "limits_deg");
  if (!lim.is_array() || lim.size() != 3)
    c.fail(mp, "expected 3 [min, max] pairs (degrees), got " + (lim.is_array() ? "an array of " + std::to_string(lim.size()) : type_name(lim)));
  for (int k = 0; k < 3; ++k) {
    const std::string kp = mp + "[" + std::to_string(k) + "]";
    if (!lim[k].is_array() || lim[k].size() != 2) c.fail(kp, "expected [min, max] in degrees");
    const double lo = number(c, lim[k][0], kp + "[0]"), hi = number(c, lim[k][1], kp + "[1]");
    if (!(lo < hi)) c.fail(kp, "expected min < max, got [" + fmt(lo) + ", " + fmt(hi) + "]");
    if (hi - lo > 360) c.fail(kp, "expected a span of at most 360 degrees, got " + fmt(hi - lo));
    f.q_min[k] = lo * kDeg;
    f.q_max[k] = hi * kDeg;
  }
  if (j.contains("home_deg")) {
    const Eigen::Vector3d h = vec3(c, j["home_deg"], path + ".home_deg");
    for (int k = 0; k < 3; ++k)
      if (h[k] * kDeg < f.q_min[k] || h[k] * kDeg > f.q_max[k])
        c.fail(path + ".home_deg[" + std::to_string(k) + "]",
               "expected a value inside limits_deg[" + std::to_string(k) + "], got " + fmt(h[k]));
    f.q_home = h * kDeg;
  } else {
    f.q_home = 0.5 * (f.q_min + f.q_max);
  }
  f.tip_radius = j.contains("tip_radius") ? number(c, j["tip_radius"], path + ".tip_radius") : 0.0;
  if (f.tip_radius < 0) c.fail(path + ".tip_radius", "expected a radius >= 0, got " + fmt(f.tip_radius));
  f.link_radius = j.contains("link_radius") ? number(c, j["link_radius"], path + ".link_radius") : 0.0;
  if (f.link_radius < 0) c.fail(path + ".link_radius", "expected a radius >= 0, got " + fmt(f.link_radius));
  if (f.link_radius > f.tip_radius)
    c.fail(path + ".link_radius", "expected at most tip_radius (" + fmt(f.tip_radius) + "), got " + fmt(f.link_radius) +
                                      ": a link wider than the fingertip would pass through the surface at every contact");
  validate_finger(f);  // backstop: the checks above should already have caught everything
  return f;
}

}  // namespace

Hand parse_hand(const std::string& text, const std::string& source) {
  const Ctx c{source};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and also out_of_range for a number too large for a double ("2E777..."),
    // which escaped as an unknown exception (found by fuzzing).
    throw Error("hand file " + source + ": not valid JSON (" + e.what() + ")");
  }
  object_at(c, j, "(top level)");
  check_keys(c, j, "(top level)", {"name", "fingers", "units"});
  Hand h;
  h.source = source;
  if (j.contains("name")) {
    if (!j["name"].is_string()) c.fail("name", "expected a string, got " + type_name(j["name"]));
    h.name = j["name"].get<std::string>();
  }
  const json& fingers = member(c, j, "(top level)", "fingers");
  if (!fingers.is_array()) c.fail("fingers", "expected an array of fingers, got " + type_name(fingers));
  if (fingers.size() < 3)
    c.fail("fingers", "expected at least 3 fingers (a grasp needs 3 contacts), got " + std::to_string(fingers.size()));
  for (size_t i = 0; i < fingers.size(); ++i)
    h.fingers.push_back(finger(c, fingers[i], "fingers[" + std::to_string(i) + "]", static_cast<int>(i)));
  return h;
}

Hand load_hand(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("hand file " + path + ": cannot be opened (expected a readable JSON file)");
  std::stringstream ss;
  ss << in.rdbuf();
  Hand h = parse_hand(ss.str(), path);
  h.source = path;
  return h;
}

std::string default_hand_path() {
  namespace fs = std::filesystem;
  std::vector<std::string> candidates;
  if (const char* d = std::getenv("STRATA_DATA_DIR"); d && *d) candidates.push_back(std::string(d) + "/hands/default.json");
  for (const char* d : {STRATA_HAND_INSTALL_DIR, STRATA_HAND_SOURCE_DIR})
    if (*d) candidates.push_back(std::string(d) + "/default.json");
  std::string tried;
  for (const auto& p : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
    tried += (tried.empty() ? "" : ", ") + p;
  }
  throw Error("default hand not found (tried: " + (tried.empty() ? std::string("nothing") : tried) +
              "); set STRATA_DATA_DIR or pass --hand FILE");
}

Hand default_hand() { return load_hand(default_hand_path()); }

std::vector<Eigen::Vector3d> home_fingertips(const Hand& hand) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(hand.fingers.size());
  for (const Finger& f : hand.fingers) out.push_back(fingertip(f, f.q_home));
  return out;
}

void validate_hand(const Hand& hand) {
  require(hand.fingers.size() >= 3, "hand " + hand.name + ": at least 3 fingers expected, got " +
                                        std::to_string(hand.fingers.size()));
  for (const Finger& f : hand.fingers) validate_finger(f);
}

}  // namespace strata
