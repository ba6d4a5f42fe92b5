// libFuzzer target: strata::fuzz::hand_json (scripts/fuzz.sh).
#include "../fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::fuzz::hand_json(data, size);
  return 0;
}
