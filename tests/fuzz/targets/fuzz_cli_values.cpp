// libFuzzer target: strata::fuzz::cli_values (scripts/fuzz.sh).
#include "../fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::fuzz::cli_values(data, size);
  return 0;
}
