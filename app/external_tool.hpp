#pragma once
// Running the external programs that draw pictures (gnuplot, headless Chromium) from the shell.
#include <string>

namespace strata::app {

/// s in single quotes, safe as one word of a /bin/sh command line.
std::string shell_quote(const std::string& s);

/// The executable `name` in a directory of $PATH, or "" when there is none.
std::string find_on_path(const std::string& name);

}  // namespace strata::app
