// Point tables: exact number output, and streamed (chunked) runs against whole-table runs.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>

#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/object.hpp"
#include "strata/geometry/point_io.hpp"
#include "strata/geometry/point_stream.hpp"

namespace strata {
namespace {

// Both ways a reader may read the text back must give the same bits.
void expect_round_trip(double x) {
  const std::string s = format_exact(x);
  double back = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), back);
  ASSERT_EQ(r.ec, std::errc()) << s;
  ASSERT_EQ(r.ptr, s.data() + s.size()) << s;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(x)) << s;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(std::strtod(s.c_str(), nullptr)), std::bit_cast<std::uint64_t>(x)) << s;
}

TEST(FormatExact, EveryFiniteDoubleReadsBackBitForBit) {
  using L = std::numeric_limits<double>;
  for (double x : {0.0, -0.0, 0.1, -1.5, 1.0 / 3, L::min(), L::denorm_min(), -L::denorm_min(), L::min() / 3,
                   L::max(), -L::max(), L::epsilon(), 1e18, 1e-300, 123456789012345678.0})
    expect_round_trip(x);
  EXPECT_EQ(format_exact(-0.0), "-0");
  EXPECT_EQ(format_exact(0.1), "0.1");  // shortest, not %.17g's 0.10000000000000001
  std::mt19937_64 rng(11);
  for (int i = 0; i < 200000; ++i) {
    // Random bit patterns cover every exponent, subnormals included; ordinary magnitudes too.
    const double bits = std::bit_cast<double>(rng());
    if (std::isfinite(bits)) expect_round_trip(bits);
    const std::uint64_t subnormal = rng() & ((std::uint64_t{1} << 52) - 1);
    expect_round_trip(std::bit_cast<double>(subnormal));
    expect_round_trip(std::ldexp(static_cast<double>(rng() >> 11), -53) * 10.0 - 5.0);
  }
}

// The same table, with its awkward parts (header, comments, blank lines, CRLF, blanks and commas,
// no final newline), cut into chunks of every small size and one large.
std::string points_table(int rows) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-2, 2);
  std::ostringstream s;
  s.precision(17);
  s << "# a comment before the header\n\n  x, y, z\r\n";
  for (int i = 0; i < rows; ++i) {
    if (i % 5 == 0) s << "# comment " << i << "\n";
    if (i % 7 == 0) s << " , \n";
    s << x(rng) << (i % 2 ? ", " : " ") << x(rng) << '\t' << x(rng) << (i % 3 ? "\n" : "\r\n");
  }
  s << "0.5,0.25,1.75";  // no newline at the end
  return s.str();
}

std::string whole_table_projection(const Object& object, const std::string& table) {
  std::istringstream in(table);
  std::ostringstream out;
  write_projection_csv(out, object.project_all(read_triples(in, "t.csv")));
  return out.str();
}

std::string streamed_projection(const Object& object, const std::string& table, std::size_t chunk) {
  std::istringstream in(table);
  std::ostringstream out;
  StreamOptions o;
  o.chunk_lines = chunk;
  project_table(object, ProjectionMode::closest, in, "t.csv", out, o);
  return out.str();
}

TEST(PointStream, ChunkedProjectionEqualsTheWholeTable) {
  const std::string table = points_table(300);
  for (const char* spec : {"egg", STRATA_MESH_DIR "/cow.off"}) {
    const auto object = make_object(spec);
    const std::string expected = whole_table_projection(*object, table);
    ASSERT_EQ(std::count(expected.begin(), expected.end(), '\n'), 302);  // header + 301 rows
    for (std::size_t chunk : {1, 2, 7, 64, 100000})
      EXPECT_EQ(streamed_projection(*object, table, chunk), expected) << spec << ", chunks of " << chunk;
  }
}

TEST(PointStream, ProgressCountsTheRowsWritten) {
  const auto egg = make_object("egg");
  std::istringstream in(points_table(40));
  std::ostringstream out;
  StreamOptions o;
  o.chunk_lines = 10;
  std::vector<long long> seen;
  o.progress = [&](long long rows) { seen.push_back(rows); };
  project_table(*egg, ProjectionMode::closest, in, "t.csv", out, o);
  ASSERT_GE(seen.size(), 5u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.back(), 41);
}

std::string error_of(const std::function<void()>& run) {
  try {
    run();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PointStream, TheFirstBadLineIsReportedWhicheverChunkItIsIn) {
  const auto egg = make_object("egg");
  std::string table = "x y z\n";
  for (int i = 0; i < 50; ++i) table += "1 2 3\n";
  const std::string late = table + "4 5 six\n1 2 3\n1 2\n";  // line 52 first, then line 54
  for (std::size_t chunk : {1, 3, 51, 1000}) {
    const std::string msg = error_of([&] { streamed_projection(*egg, late, chunk); });
    EXPECT_NE(msg.find("t.csv:52: 'six'"), std::string::npos) << msg;
  }
  // A header after data is a bad row, even when it starts a chunk.
  const std::string msg = error_of([&] { streamed_projection(*egg, table + "x y z\n", 51); });
  EXPECT_NE(msg.find("t.csv:52: 'x'"), std::string::npos) << msg;
  // Comments and blank lines before the header may fill whole chunks.
  EXPECT_NO_THROW(streamed_projection(*egg, "#\n\n#\nx y z\n1 2 3\n", 1));
}

TEST(PointStream, LiftNamesTheFirstRowThatCannotBeLifted) {
  const auto egg = make_object("egg");
  std::string table = "u v z chart\n";
  for (int i = 0; i < 40; ++i) table += "0.1 0.2 0.3 0\n";
  table += "2.0 0 0\n0.1 0.2 0.3 1\n";  // row 41: u outside the chart; row 42: no chart 1
  std::istringstream whole_in(table.substr(0, table.find("2.0")));
  std::ostringstream whole;
  std::vector<Lifted> lifted;
  for (const SurfaceCoords& c : read_coords(whole_in, "c.csv")) lifted.push_back(egg->lift(c));
  write_lift_csv(whole, lifted);
  for (std::size_t chunk : {1, 6, 1000}) {
    StreamOptions o;
    o.chunk_lines = chunk;
    std::ostringstream out;
    const std::string msg = error_of([&] {
      std::istringstream in(table);
      lift_table(*egg, ProjectionMode::closest, in, "c.csv", out, o);
    });
    EXPECT_NE(msg.find("c.csv: row 41: u = 2"), std::string::npos) << msg;
    std::istringstream good_in(table.substr(0, table.find("2.0")));
    std::ostringstream good;
    lift_table(*egg, ProjectionMode::closest, good_in, "c.csv", good, o);
    EXPECT_EQ(good.str(), whole.str()) << "chunks of " << chunk;
  }
}

}  // namespace
}  // namespace strata
