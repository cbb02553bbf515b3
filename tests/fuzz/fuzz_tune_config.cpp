#include <string>

#include "fuzz_targets.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/core/error.hpp"

namespace vssga::fuzz {

int tune_config(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  app::TuneConfig config;
  try {
    config = app::parse_tune_config(text, "fuzz.toml");
  } catch (const core::InputError&) {
    return 0;  // refused with a message: fine
  } catch (const std::exception& e) {
    fail("tune_config", e.what());  // anything else would reach the user unexplained
  }
  // Accepted: what vssga writes back (config.toml of the run) must read back the same.
  try {
    const app::TuneConfig again = app::parse_tune_config(app::to_toml(config), "round-trip");
    if (app::config_hash(again) != app::config_hash(config))
      fail("tune_config", "round trip changed the hash");
  } catch (const std::exception& e) {
    fail("tune_config", e.what());
  }
  return 0;
}

}  // namespace vssga::fuzz
