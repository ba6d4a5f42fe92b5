#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace strata::app {

namespace {
constexpr std::chrono::seconds kQuietStart{3};            // short runs stay silent
constexpr std::chrono::milliseconds kRedrawEvery{500};
}  // namespace

TerminalProgress::TerminalProgress(std::string what)
    : what_(std::move(what)), enabled_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

TerminalProgress::~TerminalProgress() {
  if (shown_) std::fputc('\n', stderr);
}

void TerminalProgress::update(long long rows) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < kQuietStart || (shown_ && now - last_ < kRedrawEvery)) return;
  last_ = now;
  shown_ = true;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r%s: %lld rows, %.0f s", what_.c_str(), rows, seconds);
  std::fflush(stderr);
}

}  // namespace strata::app
