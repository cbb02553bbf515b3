// Default runtime options of the sanitizer builds (VSSGA_SANITIZE), compiled into every
// executable of such a build: the test suites and the vssga binary that test_cli spawns.
// exitcode 66 tells a sanitizer abort apart from vssga's own statuses (1, 2, 130), which the
// CLI tests assert; errors halt, so a finding always fails the test that provoked it. An
// environment variable (ASAN_OPTIONS, UBSAN_OPTIONS, TSAN_OPTIONS) still overrides them.
#define VSSGA_SANITIZER_OPTION_FUNCTION extern "C" __attribute__((visibility("default"), used))

VSSGA_SANITIZER_OPTION_FUNCTION const char* __asan_default_options() {
  return "detect_leaks=1:exitcode=66:strict_string_checks=1:detect_stack_use_after_return=1:"
         "check_initialization_order=1:strict_init_order=1";
}

VSSGA_SANITIZER_OPTION_FUNCTION const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1:exitcode=66";
}

VSSGA_SANITIZER_OPTION_FUNCTION const char* __lsan_default_options() {
  return "exitcode=66";
}

// The suppressions cover frames of Debian's uninstrumented libtbb only (docs/RELIABILITY.md).
VSSGA_SANITIZER_OPTION_FUNCTION const char* __tsan_default_options() {
  return "halt_on_error=1:exitcode=66:second_deadlock_stack=1:"
         "suppressions=" VSSGA_TSAN_SUPPRESSIONS;
}
