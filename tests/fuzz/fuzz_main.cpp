// libFuzzer entry point; VSSGA_FUZZ_TARGET names the function of fuzz_targets.hpp.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return vssga::fuzz::VSSGA_FUZZ_TARGET(data, size);
}
