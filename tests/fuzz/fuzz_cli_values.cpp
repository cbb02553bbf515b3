#include <string_view>

#include "fuzz_targets.hpp"
#include "vssga/app/cli/cli_values.hpp"
#include "vssga/core/error.hpp"

namespace vssga::fuzz {

int cli_values(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto expect_input_error_only = [&](auto&& parse) {
    try {
      parse();
    } catch (const core::InputError&) {
    } catch (const std::exception& e) {
      fail("cli_values", e.what());
    }
  };
  expect_input_error_only([&] { (void)app::parse_number_list(text, "--q"); });
  expect_input_error_only([&] { (void)app::parse_joint_vector(text, "--q"); });
  expect_input_error_only([&] { (void)app::parse_per_axis(text, "--kp"); });
  return 0;
}

}  // namespace vssga::fuzz
