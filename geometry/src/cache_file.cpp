#include "internal/cache_file.hpp"

#include <unistd.h>

#include <atomic>
#include <string>

namespace strata::detail {
namespace {

// Temporary files are named per process and per store: two threads storing the same mesh do not
// write into one file.
std::atomic<unsigned> next_temporary{0};

}  // namespace

void store_cache_file(const std::filesystem::path& target, const std::function<bool(std::ofstream&)>& write) {
  namespace fs = std::filesystem;
  try {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    const fs::path tmp = target.string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(next_temporary++);
    bool written = false;
    {
      std::ofstream out(tmp, std::ios::binary);
      written = out && write(out);
      out.close();
      written = written && !out.fail();
    }
    if (written) fs::rename(tmp, target, ec);
    if (!written || ec) fs::remove(tmp, ec);
  } catch (...) {
    // best effort: the next run computes it again
  }
}

}  // namespace strata::detail
