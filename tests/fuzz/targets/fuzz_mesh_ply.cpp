// libFuzzer target: load_mesh on a ply file (scripts/fuzz.sh).
#include "../fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::fuzz::mesh_file(data, size, ".ply");
  return 0;
}
