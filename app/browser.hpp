#pragma once
// Headless Chromium (Debian's chromium-headless-shell, software GL): renders viewer.html into
// PNG files without a display or a GPU.
#include <filesystem>
#include <string>

namespace strata::app {

/// $STRATA_CHROMIUM, else chromium-headless-shell or chromium on PATH. Throws strata::Error
/// naming the package chromium-headless-shell when none is found.
std::string find_browser();

/// Loads file://page#hash in a window of width x height pixels and writes its screenshot to png.
/// Throws strata::Error (with the browser's last log line) when no picture comes out.
void screenshot(const std::filesystem::path& page, const std::string& hash, const std::filesystem::path& png,
                int width = 1024, int height = 768);

/// Percent-encodes a URL fragment value.
std::string url_encode(const std::string& text);

}  // namespace strata::app
