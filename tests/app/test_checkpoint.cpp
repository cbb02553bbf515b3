// Checkpoints: exact round trip; another configuration, a truncated or corrupted file refused.
#include <doctest/doctest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "app_test_support.hpp"
#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/error.hpp"

namespace {

using namespace vssga;

std::filesystem::path interrupted_run(const test::ScratchDir& scratch) {
  app::TuneRunOptions options;
  options.quiet = true;
  options.threads = 2;
  options.stop_after_generation = 3;
  REQUIRE(app::run_tuning(test::small_config(), scratch.path(), options) == 130);
  return scratch.path() / "case1" / "checkpoint.vck";
}

}  // namespace

TEST_CASE("checkpoint: read(write(state)) is the same state, bit for bit") {
  test::ScratchDir scratch("checkpoint-roundtrip");
  const auto path = interrupted_run(scratch);
  const std::string hash = app::config_hash(test::small_config());
  const ga::GaState state = app::read_checkpoint(path, {hash, 1});
  CHECK(state.next_generation == 4);
  const auto copy = scratch.path() / "copy.vck";
  app::write_checkpoint(copy, state, {hash, 1});
  CHECK(app::read_checkpoint(copy, {hash, 1}) == state);
  CHECK(test::file_text(copy) == test::file_text(path));
}

TEST_CASE("checkpoint: one of another configuration is refused") {
  test::ScratchDir scratch("checkpoint-config");
  const auto path = interrupted_run(scratch);
  CHECK_THROWS_WITH_AS((void)app::read_checkpoint(path, {"0000000000000000", 1}),
                       doctest::Contains("expected a checkpoint of this configuration"),
                       core::InputError);
}

TEST_CASE("checkpoint: a truncated or corrupted file is detected") {
  test::ScratchDir scratch("checkpoint-corrupt");
  const auto path = interrupted_run(scratch);
  const std::string hash = app::config_hash(test::small_config());
  const std::string text = test::file_text(path);
  { std::ofstream(path, std::ios::binary | std::ios::trunc) << text.substr(0, text.size() / 2); }
  CHECK_THROWS_WITH_AS((void)app::read_checkpoint(path, {hash, 1}),
                       doctest::Contains("the file is truncated or corrupted"), core::InputError);
  std::string flipped = text;
  flipped[text.size() - 10] = flipped[text.size() - 10] == '1' ? '2' : '1';
  { std::ofstream(path, std::ios::binary | std::ios::trunc) << flipped; }
  CHECK_THROWS_WITH_AS((void)app::read_checkpoint(path, {hash, 1}),
                       doctest::Contains("the file is truncated or corrupted"), core::InputError);
}

TEST_CASE(
    "checkpoint: a baseline's state travels beside the GA state; without one no field is "
    "written; a baseline field that is not a string is refused") {
  test::ScratchDir scratch("checkpoint-baseline");
  const auto path = interrupted_run(scratch);
  const std::string hash = app::config_hash(test::small_config());
  const ga::GaState state = app::read_checkpoint(path, {hash, 1});
  CHECK(app::read_checkpoint_contents(path, {hash, 1}).baseline_state.empty());
  CHECK(test::file_text(path).find("\"baseline\"") == std::string::npos);

  const auto with = scratch.path() / "with.vck";
  const std::string opaque = R"({"format":"x","costs":"3ff0000000000000"})";
  app::write_checkpoint(with, state, {hash, 1}, opaque);
  const app::CheckpointContents read = app::read_checkpoint_contents(with, {hash, 1});
  CHECK(read.state == state);
  CHECK(read.baseline_state == opaque);

  // The same state line with a baseline member of the wrong type (a valid checksum).
  std::string text = test::file_text(path);
  const std::string line = text.substr(text.find('\n') + 1);
  const std::string edited = "{\"baseline\":42," + line.substr(1, line.size() - 2);
  std::ofstream(with, std::ios::binary | std::ios::trunc)
      << app::checkpoint_file_text(edited, {hash, 1});
  CHECK_THROWS_WITH_AS((void)app::read_checkpoint_contents(with, {hash, 1}),
                       doctest::Contains("\"baseline\": expected a non-empty string, found 42"),
                       core::InputError);
}

TEST_CASE(
    "checkpoint: the state line is written by hand as nlohmann's canonical dump of it: compact, "
    "members sorted, the cache last; the header likewise") {
  test::ScratchDir scratch("checkpoint-canonical");
  const auto path = interrupted_run(scratch);
  const std::string hash = app::config_hash(test::small_config());
  const ga::GaState state = app::read_checkpoint(path, {hash, 1});
  REQUIRE(!state.history.empty());
  REQUIRE(!state.cache.empty());
  for (const std::string& baseline : {std::string(), std::string(R"({"a":"q\"uote\\"})")}) {
    CAPTURE(baseline);
    const auto copy = scratch.path() / "canonical.vck";
    app::write_checkpoint(copy, state, {hash, 1}, baseline);
    const std::string text = test::file_text(copy);
    const std::size_t newline = text.find('\n');
    const std::string header = text.substr(0, newline);
    CHECK(header == nlohmann::json::parse(header).dump());
    const std::string line = text.substr(newline + 1, text.size() - newline - 2);
    nlohmann::json document = nlohmann::json::parse(line);
    const std::string cache = document.at("cache").dump();
    document.erase("cache");
    const std::string canonical = document.dump();
    CHECK(line == canonical.substr(0, canonical.size() - 1) + ",\"cache\":" + cache + "}");
    CHECK(app::read_checkpoint_contents(copy, {hash, 1}).baseline_state == baseline);
  }
}
