#include <cstdio>
#include <cstdlib>

#include "fuzz_targets.hpp"

namespace vssga::fuzz {

void fail(const char* target, const char* what) {
  std::fprintf(stderr, "fuzz target %s: %s\n", target, what);
  std::abort();
}

}  // namespace vssga::fuzz
