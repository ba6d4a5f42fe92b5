// project_table / lift_table: a TBB pipeline over chunks of lines. Reading, checking the table's
// rules and writing are serial and in input order; parsing, answering and formatting a chunk run
// on any thread, several chunks at a time, so a 2-core machine keeps both cores busy while the
// serial ends stream. An error is kept with its chunk and raised when that chunk's turn to be
// written comes, so the error reported is the first in input order, as in a whole-table read.
#include "strata/geometry/point_stream.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <ostream>

#include "internal/table_reader.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/point_io.hpp"

namespace strata {
namespace {

struct Chunk {
  detail::TableChunk lines;
  detail::TableRows rows;
  std::string text;            ///< the answer rows, formatted
  std::exception_ptr failure;  ///< the chunk's first error, raised in the writing stage
};

// Answers one chunk's rows into chunk.text (any thread).
using Answer = std::function<void(Chunk& chunk)>;

void run_pipeline(std::istream& in, const std::string& source, int min_fields, int max_fields, const char* header,
                  std::ostream& out, const StreamOptions& options, const Answer& answer) {
  require(options.chunk_lines >= 1, "chunk size must be at least one line");
  detail::TableReader reader(in, source, min_fields, max_fields);
  out << header;
  std::atomic<bool> failed = false;  // stop reading once a chunk has failed
  using Ptr = std::shared_ptr<Chunk>;
  // One stage's work on a chunk, unless an earlier stage failed on it; an error stays with the chunk.
  const auto step = [&failed](const Ptr& chunk, auto&& work) {
    if (chunk->failure) return;
    try {
      work(*chunk);
    } catch (...) {
      chunk->failure = std::current_exception();
      failed = true;
    }
  };
  long long written = 0;
  // Tokens in flight: enough to keep every core busy while one chunk is read and one written.
  const std::size_t tokens = 2 * static_cast<std::size_t>(tbb::this_task_arena::max_concurrency()) + 2;
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, Ptr>(tbb::filter_mode::serial_in_order,
                                  [&](tbb::flow_control& fc) -> Ptr {
                                    auto chunk = std::make_shared<Chunk>();
                                    bool more = !failed;
                                    step(chunk, [&](Chunk& c) { more = more && reader.read(c.lines, options.chunk_lines); });
                                    if (more || chunk->failure) return chunk;
                                    fc.stop();
                                    return nullptr;
                                  }) &
          tbb::make_filter<Ptr, Ptr>(tbb::filter_mode::parallel,
                                     [&](Ptr chunk) {
                                       step(chunk, [](Chunk& c) { detail::TableReader::parse(c.lines); });
                                       return chunk;
                                     }) &
          tbb::make_filter<Ptr, Ptr>(tbb::filter_mode::serial_in_order,
                                     [&](Ptr chunk) {
                                       step(chunk, [&](Chunk& c) { reader.accept(c.lines, c.rows); });
                                       chunk->lines = {};  // the raw text is no longer needed
                                       return chunk;
                                     }) &
          tbb::make_filter<Ptr, Ptr>(tbb::filter_mode::parallel,
                                     [&](Ptr chunk) {
                                       step(chunk, answer);
                                       return chunk;
                                     }) &
          tbb::make_filter<Ptr, void>(tbb::filter_mode::serial_in_order, [&](Ptr chunk) {
            if (chunk->failure) std::rethrow_exception(chunk->failure);
            out << chunk->text;
            if (!out) throw Error("cannot write the output (disk full or stream closed?)");
            written += static_cast<long long>(chunk->rows.values.size());
            if (options.progress) options.progress(written);
          }));
  out.flush();
  if (!out) throw Error("cannot write the output (disk full or stream closed?)");
}

// Rows of a chunk formatted in parallel slices, joined in order.
template <typename Format>
void format_rows(std::size_t n, std::string& text, Format format) {
  constexpr std::size_t kSlice = 2048;
  std::vector<std::string> slices((n + kSlice - 1) / kSlice);
  tbb::parallel_for(std::size_t{0}, slices.size(), [&](std::size_t s) {
    std::string& t = slices[s];
    t.reserve(kSlice * 200);
    for (std::size_t i = s * kSlice; i < std::min(n, (s + 1) * kSlice); ++i) format(t, i);
  });
  std::size_t total = 0;
  for (const std::string& s : slices) total += s.size();
  text.reserve(total);
  for (const std::string& s : slices) text += s;
}

}  // namespace

void project_table(const Object& object, ProjectionMode mode, std::istream& in, const std::string& source,
                   std::ostream& out, const StreamOptions& options) {
  run_pipeline(in, source, 3, 3, projection_csv_header(), out, options, [&](Chunk& chunk) {
    const auto& values = chunk.rows.values;
    std::vector<Vec3> points(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) points[i] = Vec3(values[i][0], values[i][1], values[i][2]);
    const std::vector<Projection> answers = object.project_all(points, mode);
    format_rows(answers.size(), chunk.text, [&](std::string& t, std::size_t i) { append_projection_row(t, answers[i]); });
  });
}

void lift_table(const Object& object, ProjectionMode mode, std::istream& in, const std::string& source,
                std::ostream& out, const StreamOptions& options) {
  run_pipeline(in, source, 3, 4, lift_csv_header(), out, options, [&](Chunk& chunk) {
    const detail::TableRows& rows = chunk.rows;
    const std::size_t n = rows.values.size();
    std::vector<Lifted> answers(n);
    // Rows are lifted in parallel; the error reported is the first row's, as in a serial loop.
    std::mutex first_mutex;
    std::size_t first_bad = n;
    std::string first_message;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        std::string message;
        try {
          const SurfaceCoords c = coords_of_row(rows.values[i], rows.fields[i], "");
          try {
            answers[i] = object.lift(c, mode);
          } catch (const Error& e) {  // the row is well formed but cannot be lifted
            message = source + ": row " + std::to_string(rows.first_row + static_cast<long long>(i) + 1) + ": " + e.what();
          }
        } catch (const Error& e) {  // the row's chart column is not a chart id
          message = source + ":" + std::to_string(rows.lines[i]) + ": " + e.what();
        }
        if (message.empty()) continue;
        const std::lock_guard lock(first_mutex);
        if (i < first_bad) first_bad = i, first_message = std::move(message);
        return;  // the rest of this range cannot come first
      }
    });
    if (first_bad < n) throw Error(first_message);
    format_rows(n, chunk.text, [&](std::string& t, std::size_t i) { append_lift_row(t, answers[i]); });
  });
}

}  // namespace strata
