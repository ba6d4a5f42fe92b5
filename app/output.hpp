#pragma once
// Output that is either complete or absent: files are written next to their
// destination under a temporary name and renamed into place only on success.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace strata::app {

/// Writes `path` by calling write(stream); "-" means standard output. On any exception
/// the temporary file is removed and the exception propagates; `path` is untouched.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// A directory filled under a temporary name and renamed to `final_dir` by commit().
/// Destroyed without commit(), it removes everything it wrote.
class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path final_dir);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  /// Where to write the files now.
  const std::filesystem::path& path() const { return staging_; }
  /// Replaces final_dir (if it exists) by the staged directory.
  void commit();

 private:
  std::filesystem::path final_, staging_;
  bool committed_ = false;
};

}  // namespace strata::app
