#pragma once
// The scene a viewer page draws, built from a run directory (plan.json, trajectory.csv,
// hand.json): the object's triangles in the object frame, the hand's fixed geometry, and the
// trajectory decimated to at most max_frames samples with every segment boundary kept.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

namespace strata {
class Object;
}

namespace strata::app {

/// One full-rate sample as read back from trajectory.csv (only what the pictures use).
struct RunSample {
  double t = 0;
  std::vector<double> z;
  std::vector<bool> contact;
};

struct RunScene {
  nlohmann::json data;             ///< what viewer_page() inlines (format: docs/viewer.md)
  std::vector<RunSample> samples;  ///< every row of trajectory.csv
};

/// Reads the run in `dir`. `object`, when given, is the planned object: it adds each relocation's
/// projection on the surface (Fig. 3). Throws strata::Error naming the file at fault.
RunScene load_run_scene(const std::filesystem::path& dir, const Object* object = nullptr,
                        std::size_t max_frames = 6000);

}  // namespace strata::app
