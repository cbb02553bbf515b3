vssga_add_test_suite(test_ga
  SOURCES
    main.cpp
    test_contained_run.cpp
    test_encoding.cpp
    test_ga_config.cpp
    test_genetic_algorithm.cpp
    test_genome.cpp
    test_operators.cpp
    test_recentred.cpp
    test_search_space.cpp
    test_stagnation_monitor.cpp
  LIBS vssga::ga
  TSAN)
