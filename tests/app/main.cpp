#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>
#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
  // spdlog's registry is created on first use. Created here, on the main thread, before any
  // test starts a thread, so that the runs' threads only read it: Debian's libspdlog is not
  // instrumented, and ThreadSanitizer would not see the guard of a lazy first use from two
  // threads at once (as vssga's own main() also creates its logger first).
  (void)spdlog::default_logger_raw();
  return doctest::Context(argc, argv).run();
}
