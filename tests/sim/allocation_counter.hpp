#pragma once
/// Counts every global operator new in this test binary, to prove kernels allocate nothing.
#include <cstddef>

namespace vssga::test {
/// Number of global allocations made so far by any thread.
std::size_t allocation_count() noexcept;
}  // namespace vssga::test
