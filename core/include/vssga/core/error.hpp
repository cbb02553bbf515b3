#pragma once
/// Error types shared by every module.
///
/// Convention: validation at a boundary throws `InputError`, whose message names the offending
/// field or argument, what was expected and what was found. Internal invariants use `assert`.

#include <stdexcept>
#include <string>
#include <string_view>

namespace vssga::core {

/// Bad input from a user: a configuration field, a command-line argument, a file.
/// `what()` reads "<field>: expected <expected>, found <found>", always one line: control
/// characters in the parts are escaped (\n, \x00, ...) and over-long parts are cut (the field
/// at 200 bytes, expected at 400, found at 300, a free-form message at 2000), so echoing what
/// a user typed can neither break the line nor flood the terminal.
class InputError : public std::runtime_error {
 public:
  InputError(std::string_view field, std::string_view expected, std::string_view found);
  /// A free-form message; prefer the three-part constructor.
  explicit InputError(const std::string& message);

  [[nodiscard]] const std::string& field() const noexcept { return field_; }

  /// The same error with `context` in front of its message ("case 2: gains.kp_max: ..."),
  /// keeping field(): callers that add where an error arose do not lose what it names.
  [[nodiscard]] InputError with_context(std::string_view context) const;

 private:
  std::string field_;
};

/// Formats a double the way error messages and reports print it: shortest round-trip form.
[[nodiscard]] std::string format_number(double value);

}  // namespace vssga::core
