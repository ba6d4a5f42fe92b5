#pragma once
// Where the command line keeps what it computed for a mesh and can reuse in the next run
// (disk parameterisations, MeshObjectOptions::chart_cache).
#include <string>

namespace strata::app {

/// $STRATA_CACHE_DIR ("none": no cache), else $XDG_CACHE_HOME/strata, else $HOME/.cache/strata;
/// "" (no cache) when none of them is set.
std::string chart_cache_folder();

}  // namespace strata::app
