#include "terminate_handler.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>

namespace vssga::app {
namespace {

/// Writes without allocating: memory may be what ran out.
void write_error(const char* text) {
  std::size_t left = std::strlen(text);
  while (left > 0) {
    const ssize_t written = ::write(STDERR_FILENO, text, left);
    if (written <= 0) return;
    text += written;
    left -= static_cast<std::size_t>(written);
  }
}

[[noreturn]] void on_terminate() {
  if (const std::exception_ptr error = std::current_exception()) {
    try {
      std::rethrow_exception(error);
    } catch (const std::bad_alloc&) {
      write_error(kOutOfMemoryError);
      std::_Exit(2);
    } catch (const std::runtime_error& e) {
      if (std::strstr(e.what(), "pthread_create") != nullptr) {
        write_error(
            "vssga: error: threads: expected memory and processes to start the evaluator "
            "threads (ulimit -v, -u?), found ");
        write_error(e.what());
        write_error("\n");
        std::_Exit(2);
      }
    } catch (...) {
    }
  }
  __gnu_cxx::__verbose_terminate_handler();
  std::abort();  // not reached: the verbose handler aborts
}

}  // namespace

void install_terminate_handler() {
  std::set_terminate(on_terminate);
}

}  // namespace vssga::app
