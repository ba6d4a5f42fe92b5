// strata project / lift stream their tables: chunked runs give the same output, memory does not
// grow with the number of points, and an error in a late chunk still leaves no output file.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <random>

#include "cli_support.hpp"

namespace strata::test {
namespace {

const std::string kCow = "'" STRATA_MESH_DIR "/cow.off'";

void write_points(const std::filesystem::path& file, int rows, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-0.6, 0.6);
  std::ofstream out(file);
  out.precision(17);
  out << "x,y,z\n";
  for (int i = 0; i < rows; ++i) out << x(rng) << ',' << x(rng) << ',' << x(rng) << '\n';
}

TEST(CliStreaming, ChunkedOutputEqualsOneChunkOutput) {
  ScratchDir dir;
  write_points(dir.path / "p.csv", 3000, 5);
  RunResult one = run_strata("project --object " + kCow + " --points p.csv --out one.csv --chunk-lines 100000", dir.path);
  RunResult many = run_strata("project --object " + kCow + " --points p.csv --out many.csv --chunk-lines 37", dir.path);
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(many.status, 0) << many.err;
  const std::string a = slurp(dir.path / "one.csv");
  EXPECT_EQ(count_lines(a), 3001);
  EXPECT_EQ(a, slurp(dir.path / "many.csv"));
  // lift the (u, v, z, chart) columns back, in chunks too: the points come back.
  std::istringstream rows(a);
  std::string line;
  std::ofstream coords(dir.path / "c.csv");
  std::getline(rows, line);
  while (std::getline(rows, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    coords << f[0] << ' ' << f[1] << ' ' << f[2] << ' ' << f[10] << '\n';
  }
  coords.close();
  RunResult lift = run_strata("lift --object " + kCow + " --coords c.csv --out l.csv --chunk-lines 37", dir.path);
  ASSERT_EQ(lift.status, 0) << lift.err;
  EXPECT_EQ(count_lines(slurp(dir.path / "l.csv")), 3001);
}

TEST(CliStreaming, ABadRowInTheLastChunkLeavesNoOutput) {
  ScratchDir dir;
  write_points(dir.path / "p.csv", 500, 6);
  std::ofstream(dir.path / "p.csv", std::ios::app) << "1,2,three\n";
  spit(dir.path / "keep.csv", "previous contents\n");
  RunResult r = run_strata("project --object " + kCow + " --points p.csv --out keep.csv --chunk-lines 10", dir.path);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("p.csv:502: 'three'"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir.path / "keep.csv"), "previous contents\n");
  RunResult fresh = run_strata("project --object " + kCow + " --points p.csv --out new.csv --chunk-lines 10", dir.path);
  EXPECT_EQ(fresh.status, 2);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
    EXPECT_NE(entry.path().filename(), "new.csv");
  }
}

TEST(CliStreaming, TheChartCacheGivesTheSameOutput) {
  ScratchDir dir;
  write_points(dir.path / "p.csv", 200, 9);
  const std::string args = "'" STRATA_EXE "' project --object " + kCow + " --points p.csv --out ";
  RunResult none = run_command("STRATA_CACHE_DIR=none " + args + "none.csv", dir.path);
  RunResult cold = run_command("STRATA_CACHE_DIR=cache " + args + "cold.csv", dir.path);
  RunResult warm = run_command("STRATA_CACHE_DIR=cache " + args + "warm.csv", dir.path);
  ASSERT_EQ(none.status + cold.status + warm.status, 0) << none.err << cold.err << warm.err;
  // The disk parameterisation and the projector (with the mesh report).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path / "cache"), {}), 2);
  EXPECT_EQ(slurp(dir.path / "cold.csv"), slurp(dir.path / "none.csv"));
  EXPECT_EQ(slurp(dir.path / "warm.csv"), slurp(dir.path / "none.csv"));
  EXPECT_EQ(warm.err, none.err);
  // Damaged cache files are rebuilt: the same output.
  for (const auto& entry : std::filesystem::directory_iterator(dir.path / "cache")) {
    std::string bytes = slurp(entry.path());
    bytes[bytes.size() / 2] ^= 0x55;
    std::ofstream(entry.path(), std::ios::binary) << bytes;
  }
  RunResult damaged = run_command("STRATA_CACHE_DIR=cache " + args + "damaged.csv", dir.path);
  ASSERT_EQ(damaged.status, 0) << damaged.err;
  EXPECT_EQ(slurp(dir.path / "damaged.csv"), slurp(dir.path / "none.csv"));
  EXPECT_EQ(damaged.err, none.err);
}

// Peak resident memory (kB) of a shell command, from the kernel's account of the child.
long peak_rss_kb(const std::string& command, const std::filesystem::path& dir) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    execl("/bin/sh", "sh", "-c", ("exec " + command + " >/dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  return usage.ru_maxrss;
}

TEST(CliStreaming, PeakMemoryDoesNotGrowWithThePoints) {
  // 10x the points, same chunks: a run that held every point and answer would need ~80 MB more
  // (before streaming: 60k points 20 MB, 600k 100 MB). Both inputs are long enough to fill every
  // chunk in flight, so the streamed runs peak alike (~14 MB).
  ScratchDir dir;
  write_points(dir.path / "small.csv", 60000, 7);
  write_points(dir.path / "large.csv", 600000, 8);
  const std::string run = "'" STRATA_EXE "' project --object sphere:0.5 --chunk-lines 2000 --out out.csv --points ";
  const long small = peak_rss_kb(run + "small.csv", dir.path);
  const long large = peak_rss_kb(run + "large.csv", dir.path);
  EXPECT_LT(large, small * 3 / 2) << "peak RSS " << small << " kB for 60k points, " << large << " kB for 600k";
  EXPECT_EQ(count_lines(slurp(dir.path / "out.csv")), 600001);
}

}  // namespace
}  // namespace strata::test
