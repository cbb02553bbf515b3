// Command-line values: wrong counts, non-numbers, NaN and inf are named; one number rule.
#include <doctest/doctest.h>

#include <functional>

#include "vssga/app/cli/cli_values.hpp"
#include "vssga/app/cli/command_dynamics.hpp"
#include "vssga/app/cli/command_simulate.hpp"
#include "vssga/app/cli/command_sweep.hpp"
#include "vssga/app/cli/command_tune.hpp"
#include "vssga/app/cli/option_checks.hpp"
#include "vssga/app/io/numbers.hpp"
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

TEST_CASE("numbers: one rule, decimal only, for integers and reals") {
  using Kind = app::IntegerText::Kind;
  CHECK(app::read_integer("42").value == 42);
  CHECK(app::read_integer("+7").value == 7);
  CHECK(app::read_integer("-3").value == -3);
  CHECK(app::read_integer("010").value == 10);  // never octal
  for (const char* text : {"0x10", "1e3", "2.0", "", "+", "+-1", " 1", "1 ", "12abc"}) {
    CAPTURE(text);
    CHECK(app::read_integer(text).kind == Kind::NotAnInteger);
  }
  CHECK(app::read_integer("99999999999999999999").kind == Kind::OutOfRange);
  CHECK(app::read_integer("99999999999999999999x").kind == Kind::NotAnInteger);
  CHECK(app::read_number("0x10").kind == app::NumberText::Kind::NotANumber);
  CHECK(app::read_number("0x1p3").kind == app::NumberText::Kind::NotANumber);
  CHECK(app::read_number("1e400").kind == app::NumberText::Kind::OutOfRange);
  CHECK(app::read_number("2s").kind == app::NumberText::Kind::NotANumber);
}

TEST_CASE("numbers: every numeric option of every command goes through the one parser") {
  CLI::App app;
  app::register_dynamics_command(app);
  app::register_simulate_command(app);
  app::register_tune_command(app);
  app::register_verify_command(app);
  app::register_sweep_command(app);
  app::register_report_command(app);
  app::check_every_number(app);
  int numeric = 0;
  const std::function<void(CLI::App&)> visit = [&](CLI::App& command) {
    for (CLI::Option* option : command.get_options()) {
      const std::string type = option->get_type_name();
      if (!(type.starts_with("INT") || type.starts_with("UINT") || type.starts_with("FLOAT")))
        continue;
      ++numeric;
      INFO(command.get_name() << " " << option->get_name());
      CLI::Validator* check = nullptr;
      CHECK_NOTHROW(check = option->get_validator(app::kNumberCheckName));
      // Attached by transform(): CLI11 converts the text the check rewrote.
      if (check != nullptr) CHECK(check->get_modifying());
    }
    for (CLI::App* sub : command.get_subcommands([](CLI::App*) { return true; })) visit(*sub);
  };
  visit(app);
  CHECK(numeric >= 14);  // tune 8, simulate 3, sweep 2, verify 1
  // The text CLI11 converts is the checked value in plain decimal: "010" is ten, not octal 8.
  std::string text = "010";
  CHECK(app::in_range({0, 100})(text).empty());
  CHECK(text == "10");
  text = "+3e-1";
  CHECK(app::number_in(0, 1, "a fraction")(text).empty());
  CHECK(text == "0.3");
  text = "0x10";
  CHECK(app::number_in(0, 100, "seconds")(text) == "expected seconds in 0..100, found 0x10");
}
