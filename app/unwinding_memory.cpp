// The vssga executable's global operator new and delete: the default ones, plus a reserve of
// memory for the unwinding after running out of it.
//
// vssga reports std::bad_alloc (a limit such as ulimit -v, or a full machine) as a named error:
// exit 2, or one failed run in a sweep whose other runs go on. That report needs the unwinding
// to finish, and nlohmann::json's destructor allocates: a stack, to destroy nested arrays and
// objects without recursion (nlohmann/json#4653 and #5135, open in 3.11). An allocation failing
// in a destructor ends the process with std::terminate (abort, exit 134, a core file). So while
// an exception is in flight or being handled, an allocation that malloc cannot serve is served
// from a static reserve instead, which only threads that are unwinding or handling an exception
// draw on (a new-handler that merely freed memory would let a thread that is still running
// normally, another run of a sweep, take it first). Elsewhere a failure throws
// std::bad_alloc, as the default operator new does; a destructor that allocates outside any
// exception can still end the process when memory runs out there. The reserve is free again
// once every block taken from it is deleted.
//
// Compiled into the executable, not a library, so that it replaces the allocation functions of
// vssga alone (not of Python's process through the module). app/CMakeLists.txt leaves it out of
// sanitizer and fuzz builds, whose own operator new checks more.

#include <cstddef>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <new>

namespace {

constexpr std::size_t kReserveBytes = std::size_t{1} << 20;
constexpr std::size_t kAlignment = __STDCPP_DEFAULT_NEW_ALIGNMENT__;

alignas(kAlignment) unsigned char reserve[kReserveBytes];
/// The reserve is a bump allocator: `used` bytes handed out, `live` blocks not yet deleted.
/// When the last block is deleted the whole reserve is free again, so a sweep whose runs fail
/// one after the other for memory has it for each. A mutex, taken only when malloc has failed
/// or a reserve block is deleted (never in the simulation); it allocates nothing.
std::mutex reserve_mutex;
std::size_t reserve_used = 0;
std::size_t reserve_live = 0;

/// A block of the reserve, or nullptr where what is left is too small.
void* from_reserve(std::size_t size) {
  if (size > kReserveBytes) return nullptr;
  const std::size_t rounded = (size + kAlignment - 1) / kAlignment * kAlignment;
  const std::lock_guard lock(reserve_mutex);
  if (rounded > kReserveBytes - reserve_used) return nullptr;
  void* block = reserve + reserve_used;
  reserve_used += rounded;
  ++reserve_live;
  return block;
}

void back_to_reserve() {
  const std::lock_guard lock(reserve_mutex);
  if (--reserve_live == 0) reserve_used = 0;
}

bool in_reserve(const void* p) {
  const auto* byte = static_cast<const unsigned char*>(p);
  return byte >= reserve && byte < reserve + kReserveBytes;
}

void* allocate(std::size_t size) {
  if (size == 0) size = 1;
  while (true) {
    if (void* p = std::malloc(size)) return p;
    // In flight, or being handled: the cleanup of a failed copy runs inside catch (...)
    // (std::map's copy, for one), where the exception no longer counts as uncaught.
    if (std::uncaught_exceptions() > 0 || std::current_exception() != nullptr) {
      if (void* p = from_reserve(size)) return p;
    }
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void release(void* p) noexcept {
  if (p == nullptr) return;
  if (in_reserve(p)) {
    back_to_reserve();
  } else {
    std::free(p);
  }
}

}  // namespace

void* operator new(std::size_t size) {
  return allocate(size);
}
void* operator new[](std::size_t size) {
  return allocate(size);
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  release(p);
}
