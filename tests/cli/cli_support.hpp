#pragma once
// Runs the strata executable as a user would, capturing stdout, stderr and the exit status.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace strata::test {

struct RunResult {
  int status = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void spit(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

/// A fresh scratch directory per test, removed afterwards.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    path = std::filesystem::temp_directory_path() /
           ("strata-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() { std::filesystem::remove_all(path); }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

/// Runs a shell command line in dir, capturing its output and exit status.
inline RunResult run_command(const std::string& command_line, const std::filesystem::path& dir) {
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  const std::string cmd = "cd '" + dir.string() + "' && " + command_line + " > '" + out + "' 2> '" + err + "'";
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// Runs `strata <args>` in dir (shell syntax allowed in args, e.g. "< file"). No chart cache
/// (STRATA_CACHE_DIR=none): every test computes what it checks, and nothing is left in $HOME.
inline RunResult run_strata(const std::string& args, const std::filesystem::path& dir) {
  return run_command("STRATA_CACHE_DIR=none '" STRATA_EXE "' " + args, dir);
}

/// run_strata under `timeout`: a run longer than `seconds` ends with status 124.
inline RunResult run_strata_within(int seconds, const std::string& args, const std::filesystem::path& dir) {
  return run_command("STRATA_CACHE_DIR=none timeout " + std::to_string(seconds) + " '" STRATA_EXE "' " + args, dir);
}

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace strata::test
