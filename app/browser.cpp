#include "browser.hpp"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <unistd.h>

#include "external_tool.hpp"
#include "strata/geometry/error.hpp"

namespace strata::app {
namespace fs = std::filesystem;
namespace {

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find("ERROR") != std::string::npos || line.find("Uncaught") != std::string::npos) last = line;
  return last;
}

}  // namespace

std::string find_browser() {
  if (const char* env = std::getenv("STRATA_CHROMIUM"); env && *env) {
    if (::access(env, X_OK) != 0) throw Error(std::string("STRATA_CHROMIUM='") + env + "' is not an executable (the pictures need a headless "
                  "browser: Debian package chromium-headless-shell)");
    return env;
  }
  for (const char* name : {"chromium-headless-shell", "chromium"})
    if (std::string p = find_on_path(name); !p.empty()) return p;
  throw Error("no headless browser to draw the pictures: install the Debian package chromium-headless-shell "
              "(scripts/setup-debian.sh) or set STRATA_CHROMIUM");
}

std::string url_encode(const std::string& text) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == ',') out += static_cast<char>(c);
    else out += '%', out += hex[c >> 4], out += hex[c & 15];
  }
  return out;
}

void screenshot(const fs::path& page, const std::string& hash, const fs::path& png, int width, int height) {
  const std::string browser = find_browser();
  // A fresh profile per run: nothing is read from or left in $HOME.
  std::string profile = (fs::temp_directory_path() / "strata-chromium-XXXXXX").string();
  if (!::mkdtemp(profile.data())) throw Error("cannot make a temporary browser profile in " + fs::temp_directory_path().string());
  const fs::path log = fs::path(profile) / "browser.log";
  std::error_code ec;
  fs::remove(png, ec);
  const std::string url = "file://" + fs::absolute(page).string() + (hash.empty() ? "" : "#" + hash);
  // No GPU: SwiftShader's software GL. The virtual-time budget lets the page finish drawing.
  const std::string cmd = "timeout 120 " + shell_quote(browser) +
      " --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader --use-angle=swiftshader"
      " --disable-background-networking --disable-component-update --disable-sync --no-first-run"
      " --hide-scrollbars --user-data-dir=" + shell_quote(profile) +
      " --window-size=" + std::to_string(width) + "," + std::to_string(height) +
      " --virtual-time-budget=10000 --screenshot=" + shell_quote(fs::absolute(png).string()) + " " + shell_quote(url) +
      " >" + shell_quote(log.string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const bool ok = rc == 0 && fs::exists(png, ec) && fs::file_size(png, ec) > 0;
  const std::string why = ok ? "" : last_line(log);
  fs::remove_all(profile, ec);
  if (!ok)
    throw Error("headless browser " + browser + " did not render " + png.filename().string() +
                (why.empty() ? " (exit status " + std::to_string(rc) + ")" : ": " + why));
}

}  // namespace strata::app
