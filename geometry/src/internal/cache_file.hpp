#pragma once
// Internal: how the caches (chart_cache.cpp, projector_cache.cpp) put a file in place, whole or
// not at all, so that a reader never sees half a file and two writers never share one.
#include <filesystem>
#include <fstream>
#include <functional>

namespace strata::detail {

/// Writes `target` through `write` into a temporary file next to it (named per process and per
/// call), renamed over `target` only if `write` returned true and every byte reached the disk;
/// otherwise the temporary is removed and `target` stays as it was. Creates the folder. Throws
/// nothing: a cache is best effort.
void store_cache_file(const std::filesystem::path& target, const std::function<bool(std::ofstream&)>& write);

}  // namespace strata::detail
