#pragma once
// Progress of a long streamed run on stderr, for a person watching a terminal: nothing when
// stderr is redirected (logs, tests, pipes) and nothing for runs shorter than a few seconds.
#include <chrono>
#include <string>

namespace strata::app {

class TerminalProgress {
 public:
  /// `what` starts the line ("strata project").
  explicit TerminalProgress(std::string what);
  /// Ends the progress line so that what follows (a summary, an error) starts on its own line.
  ~TerminalProgress();
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;

  /// `rows` done so far; redraws the line at most twice a second, from the third second on.
  void update(long long rows);

 private:
  std::string what_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace strata::app
