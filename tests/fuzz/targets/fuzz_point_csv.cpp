// libFuzzer target: strata::fuzz::point_csv (scripts/fuzz.sh).
#include "../fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::fuzz::point_csv(data, size);
  return 0;
}
