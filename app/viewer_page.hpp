#pragma once
// viewer.html: the page template (app/viewer/viewer.html, embedded at build time) with three.js
// and a run's scene data inlined, so that the file works from file:// with no network.
#include <nlohmann/json.hpp>
#include <string>

namespace strata::app {

/// Directory of Debian's libjs-three: $STRATA_THREE_DIR if set, else /usr/share/javascript/three.
std::string three_dir();

/// The complete page for `data` (viewer_data.hpp). Throws strata::Error naming the package
/// libjs-three when three.js or its OrbitControls cannot be read.
std::string viewer_page(const nlohmann::json& data);

}  // namespace strata::app
