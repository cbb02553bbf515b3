// Checkpoints: exact round trip; another configuration, a truncated or corrupted file refused.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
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

TEST_CASE("checkpoint policy: due after the interval and ten times the last write's time") {
  using std::chrono::milliseconds;
  using std::chrono::nanoseconds;
  using std::chrono::seconds;
  // An interval of zero: after every generation, whatever the write took.
  CHECK(app::checkpoint_due(nanoseconds(0), seconds(5), milliseconds(0)));
  // A small checkpoint: the interval decides.
  CHECK_FALSE(app::checkpoint_due(milliseconds(1999), milliseconds(1), milliseconds(2000)));
  CHECK(app::checkpoint_due(milliseconds(2000), milliseconds(1), milliseconds(2000)));
  // A large one (a write of 1 s): ten times its write time.
  CHECK_FALSE(app::checkpoint_due(milliseconds(9999), seconds(1), milliseconds(2000)));
  CHECK(app::checkpoint_due(seconds(10), seconds(1), milliseconds(2000)));
  CHECK(app::checkpoint_due(seconds(10), seconds(1), milliseconds(10000)));
  CHECK_FALSE(app::checkpoint_due(seconds(10), seconds(1), milliseconds(10001)));
}

TEST_CASE("checkpoint policy: the bytes written stay linear in the run as its cache grows") {
  // A model of the run of issue 25 (population 1000, 999 generations): each generation adds
  // 1000 evaluations (about 800 bytes each) to the checkpoint and takes 50 ms; the disk writes
  // 200 MB/s. A fixed 2 s interval writes bytes that grow with the square of the run; the
  // policy keeps the writes' time within a tenth of the run, and the bytes with it.
  using std::chrono::duration_cast;
  using std::chrono::nanoseconds;
  const double bytes_per_generation = 1000 * 800.0, write_speed = 200e6;
  const nanoseconds generation = std::chrono::milliseconds(50);
  for (const int generations : {999, 9999}) {
    INFO("generations " << generations);
    nanoseconds now{0}, saved_at{0}, last_write{0}, writing{0};
    double written = 0;
    for (int g = 1; g <= generations; ++g) {
      now += generation;
      if (!app::checkpoint_due(now - saved_at, last_write, app::kCheckpointInterval)) continue;
      const double bytes = bytes_per_generation * g;
      last_write = duration_cast<nanoseconds>(std::chrono::duration<double>(bytes / write_speed));
      now += last_write;
      writing += last_write;
      written += bytes;
      saved_at = now;
    }
    // Each write is followed by at least ten times its time of computing, so the writes take
    // at most a tenth of the computing time, plus the last (the largest) write.
    const nanoseconds computing = now - writing;
    CHECK(writing <= computing / app::kCheckpointWriteFactor + last_write);
    // So the bytes: at most what the disk writes in a tenth of the computing time, plus the
    // last checkpoint's bytes; a fixed 2 s interval writes several times more.
    const double seconds_computing = static_cast<double>(computing.count()) * 1e-9;
    CHECK(written <= write_speed * seconds_computing / app::kCheckpointWriteFactor +
                         bytes_per_generation * generations);
    double fixed = 0;
    for (int g = 40; g <= generations; g += 40) fixed += bytes_per_generation * g;
    CHECK(fixed > 2 * written);
  }
}

TEST_CASE("checkpoint policy: a run's results do not depend on its checkpoints") {
  // The same run with a checkpoint after every generation and with the default policy: the
  // same result files, bit for bit.
  std::map<std::string, std::string> results[2];
  for (const int interval_ms : {0, 2000}) {
    test::ScratchDir scratch(fmt::format("checkpoint-policy-{}", interval_ms));
    app::TuneRunOptions options;
    options.quiet = true;
    options.threads = 2;
    options.checkpoint_interval = std::chrono::milliseconds(interval_ms);
    REQUIRE(app::run_tuning(test::small_config(), scratch.path(), options) == 0);
    for (const char* file : {"best.json", "history.csv", "transitions.csv"}) {
      std::ifstream in(scratch.path() / "case1" / file, std::ios::binary);
      results[interval_ms == 0 ? 0 : 1][file] = std::string(std::istreambuf_iterator<char>(in), {});
    }
    CHECK_FALSE(std::filesystem::exists(scratch.path() / "case1" / "checkpoint.vck"));
  }
  CHECK(results[0] == results[1]);
  CHECK(results[0]["history.csv"].size() > 100);
}
