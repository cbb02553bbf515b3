// Command-line values: wrong counts, non-numbers, NaN and inf are named.
#include <doctest/doctest.h>

#include "vssga/app/cli/cli_values.hpp"
#include "vssga/core/error.hpp"

using namespace vssga;

TEST_CASE("cli values: six numbers parse, spaces allowed") {
  const sim::JointVector q = app::parse_joint_vector("1, 2,3 ,4,5,-6.5e-1", "--q");
  CHECK(q[5] == -0.65);
}

TEST_CASE("cli values: wrong count, non-number, NaN and inf are refused naming the argument") {
  CHECK_THROWS_WITH_AS((void)app::parse_joint_vector("1,2,3", "--q"),
                       "--q: expected 6 comma-separated numbers, found 3 in \"1,2,3\"",
                       core::InputError);
  CHECK_THROWS_WITH_AS((void)app::parse_joint_vector("1,2,x,4,5,6", "--qd"),
                       "--qd: expected comma-separated numbers, found \"x\" at position 3",
                       core::InputError);
  CHECK_THROWS_WITH_AS((void)app::parse_joint_vector("1,2,3,4,5,nan", "--q"),
                       "--q: expected finite numbers, found nan at position 6", core::InputError);
  CHECK_THROWS_WITH_AS((void)app::parse_joint_vector("inf,2,3,4,5,6", "--qdd"),
                       "--qdd: expected finite numbers, found inf at position 1", core::InputError);
  CHECK_THROWS_WITH_AS(
      (void)app::parse_joint_vector("1,,3,4,5,6", "--q"),
      "--q: expected comma-separated numbers, found an empty item at position 2 in \"1,,3,4,5,6\"",
      core::InputError);
}

TEST_CASE("cli values: one value applies to all six axes") {
  CHECK(app::parse_per_axis("35000", "--kp") == sim::JointVector::Constant(35000));
  CHECK_THROWS_WITH_AS(
      (void)app::parse_per_axis("1,2", "--kv"),
      "--kv: expected 1 number (all axes) or 6 comma-separated numbers, found 2 in \"1,2\"",
      core::InputError);
}
