#include "external_tool.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace strata::app {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t a = 0, b; a <= dirs.size(); a = b + 1) {
    b = dirs.find(':', a);
    if (b == std::string::npos) b = dirs.size();
    const std::filesystem::path p = std::filesystem::path(dirs.substr(a, b - a)) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

}  // namespace strata::app
