vssga_add_test_suite(test_core
  SOURCES
    main.cpp
    test_atomic_file.cpp
    test_batch_evaluator.cpp
    test_contained_problem.cpp
    test_error.cpp
    test_rng_streams.cpp
    test_statistics.cpp
  LIBS vssga::core
  TSAN)
