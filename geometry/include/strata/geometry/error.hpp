#pragma once
// The one exception type of strata. Every library function that cannot do what
// it was asked throws strata::Error with a message that says what was wrong and
// what the caller can do about it; the command line prints it on one line and
// exits with status 2.
#include <stdexcept>
#include <string>

namespace strata {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// Throws strata::Error(message) unless condition holds (argument checks).
inline void require(bool condition, const std::string& message) {
  if (!condition) throw Error(message);
}

/// The same for a literal message: no std::string is built unless the check fails (hot paths).
inline void require(bool condition, const char* message) {
  if (!condition) throw Error(message);
}

}  // namespace strata
