vssga_add_test_suite(test_core
  SOURCES
    main.cpp
    test_atomic_file.cpp
    test_batch_evaluator.cpp
    test_contained_problem.cpp
    test_error.cpp
    test_evaluation_rendezvous.cpp
    test_rng_streams.cpp
    test_statistics.cpp
    test_tsan_canary.cpp
  LIBS vssga::core
  TSAN)

# Under ThreadSanitizer: the canary race must be reported, or the suppressions hide our code.
if(VSSGA_SANITIZE STREQUAL "thread")
  add_test(NAME "tsan canary: a race in our code behind oneTBB is reported"
    COMMAND test_core "--test-case=tsan canary*" --no-skip)
  set_tests_properties("tsan canary: a race in our code behind oneTBB is reported" PROPERTIES
    LABELS tsan PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race.*test_tsan_canary.cpp")
endif()
