#include "output.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>

#include "strata/geometry/error.hpp"

namespace strata::app {
namespace fs = std::filesystem;

namespace {
std::string unique_suffix() {
  std::random_device rd;
  return ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
}
}  // namespace

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (path == "-") {
    write(std::cout);
    std::cout.flush();
    return;
  }
  const fs::path target(path);
  const fs::path tmp = target.string() + unique_suffix();
  try {
    std::ofstream out(tmp);
    if (!out) throw Error("cannot write " + path + ": " + std::strerror(errno));
    write(out);
    out.close();
    if (!out) throw Error("cannot write " + path + " (disk full?)");
    fs::rename(tmp, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

StagedDirectory::StagedDirectory(fs::path final_dir) : final_(std::move(final_dir)) {
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) throw Error("output directory's parent " + parent.string() + " does not exist");
  staging_ = parent / (final_.filename().string() + unique_suffix());
  fs::create_directory(staging_, ec);
  if (ec) throw Error("cannot create " + staging_.string() + ": " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
  }
}

void StagedDirectory::commit() {
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    if (!fs::is_directory(final_, ec)) throw Error(final_.string() + " exists and is not a directory");
    fs::remove_all(final_, ec);
    if (ec) throw Error("cannot replace " + final_.string() + ": " + ec.message());
  }
  fs::rename(staging_, final_, ec);
  if (ec) throw Error("cannot move results into " + final_.string() + ": " + ec.message());
  committed_ = true;
}

}  // namespace strata::app
