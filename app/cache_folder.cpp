#include "cache_folder.hpp"

#include <cstdlib>
#include <filesystem>

namespace strata::app {

std::string chart_cache_folder() {
  const auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v ? v : "";
  };
  if (const std::string dir = env("STRATA_CACHE_DIR"); !dir.empty()) return dir == "none" ? "" : dir;
  if (const std::string xdg = env("XDG_CACHE_HOME"); !xdg.empty()) return (std::filesystem::path(xdg) / "strata").string();
  if (const std::string home = env("HOME"); !home.empty())
    return (std::filesystem::path(home) / ".cache" / "strata").string();
  return "";
}

}  // namespace strata::app
