#pragma once
// The pictures of a run, all drawn by the viewer page in a headless browser: viewer.html,
// snapshots/snap1..4.png (the paper's Figs. 5-8, each with a scene description snapN.json)
// and fig3.png (one relocation's fingertip path and its projection, Fig. 3).
#include <filesystem>
#include <optional>
#include <string>

#include "viewer_data.hpp"

namespace strata::app {

struct View {
  double azimuth = -35, elevation = 22;  ///< degrees, camera around the scene centre
};

/// Writes the viewer page for `scene` to `html` (directly; callers stage or rename).
void write_viewer(const RunScene& scene, const std::filesystem::path& html);

/// Renders `page` (a viewer.html) frozen at time t into png. `label` replaces the page's
/// own description after "t = ... s, "; fig3 > 0 draws that relocation's Fig. 3 instead.
void render_page(const std::filesystem::path& page, double t, const std::optional<View>& view,
                 const std::filesystem::path& png, const std::string& label = "", int fig3 = 0);

/// In dir (a run being written): viewer.html, snapshots/ and, if the run has a relocation, fig3.png.
void write_run_pictures(const std::filesystem::path& dir, const RunScene& scene);

}  // namespace strata::app
