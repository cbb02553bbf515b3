#pragma once
/// The vssga executable's std::terminate handler. An exception that reaches a noexcept boundary
/// ends the process by std::terminate; when it is the environment's (memory, or a thread that
/// cannot start: oneTBB starts its later workers from other workers, inside noexcept code, and
/// reports a failed pthread_create there), the handler writes the named error of every other
/// memory and thread failure and exits with status 2 instead of aborting. Anything else goes to
/// the default handler (the exception's type and what() on stderr, then abort: a bug).

namespace vssga::app {

/// The line both the handler and main()'s catch of std::bad_alloc write (exit 2).
inline constexpr const char* kOutOfMemoryError =
    "vssga: error: memory: expected enough memory for vssga (ulimit -v?), found out of memory "
    "(std::bad_alloc)\n";

void install_terminate_handler();

}  // namespace vssga::app
