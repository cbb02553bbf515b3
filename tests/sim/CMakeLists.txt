vssga_add_test_suite(test_sim
  SOURCES
    main.cpp
    allocation_counter.cpp
    test_reference_dynamics.cpp
    test_robot_model.cpp
    test_dynamics_properties.cpp
    test_state_dynamics.cpp
    test_condition_bound.cpp
    test_inverse_kinematics.cpp
    test_no_allocation.cpp
    test_trajectory.cpp
    test_simulation.cpp
    test_numerical_edges.cpp
    test_sin_cos.cpp
    test_lanes.cpp
    reference_loop.cpp
    test_servo_loop.cpp
  LIBS vssga::sim nlohmann_json::nlohmann_json fmt::fmt)
# test_servo_loop.cpp checks the servo stages of the kernels themselves (sim/src/kernels.hxx).
target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
