// Same seed and configuration: identical bits for 1, 2 and 4 threads, on a repeat, after a
// resume from a checkpoint, and equal to the shipped golden files.
#include <doctest/doctest.h>

#include <cstring>

#include "app_test_support.hpp"
#include "vssga/app/tune/tune_runner.hpp"

namespace {

using namespace vssga;

/// The deterministic outputs: everything but timing.csv (wall time) and the pictures.
bool compared(const std::string& relative) {
  return relative.find("timing.csv") == std::string::npos &&
         relative.find(".png") == std::string::npos && relative.find(".svg") == std::string::npos;
}

void check_same_outputs(const std::filesystem::path& a, const std::filesystem::path& b) {
  const std::vector<std::string> files_a = test::files_under(a);
  CHECK(files_a == test::files_under(b));
  int compared_count = 0;
  for (const std::string& f : files_a) {
    if (!compared(f)) continue;
    INFO("file " << f);
    CHECK(test::file_text(a / f) == test::file_text(b / f));
    ++compared_count;
  }
  CHECK(compared_count >= 7);
}

int run(const app::TuneConfig& config, const std::filesystem::path& dir, std::size_t threads,
        std::optional<int> stop_after = {}) {
  app::TuneRunOptions options;
  options.threads = threads;
  options.quiet = true;
  options.stop_after_generation = stop_after;
  return app::run_tuning(config, dir, options);
}

}  // namespace

TEST_CASE("tune determinism: 1, 2 and 4 threads and a repeat give identical files") {
  test::ScratchDir scratch("determinism");
  const app::TuneConfig config = test::small_config();
  const auto one = scratch.path() / "t1";
  REQUIRE(run(config, one, 1) == 0);
  for (const auto& [run_name, threads] : {std::pair{"t2", 2}, {"t4", 4}, {"t1-repeat", 1}}) {
    const char* name =
        run_name;  // INFO captures by reference, and clang 14 cannot capture a binding
    INFO("run " << name);
    const auto dir = scratch.path() / name;
    REQUIRE(run(config, dir, static_cast<std::size_t>(threads)) == 0);
    check_same_outputs(one, dir);
  }
}

TEST_CASE("tune resume: interrupted after generation 5 and resumed, every output byte equal") {
  test::ScratchDir scratch("resume");
  const app::TuneConfig config = test::small_config();
  const auto whole = scratch.path() / "whole";
  const auto interrupted = scratch.path() / "interrupted";
  REQUIRE(run(config, whole, 2) == 0);
  CHECK(run(config, interrupted, 2, 5) == 130);
  CHECK(std::filesystem::exists(interrupted / "case1" / "checkpoint.vck"));
  CHECK_FALSE(std::filesystem::exists(interrupted / "case1" / "best.json"));
  CHECK(run(config, interrupted, 1) == 0);
  CHECK_FALSE(std::filesystem::exists(interrupted / "case1" / "checkpoint.vck"));
  check_same_outputs(whole, interrupted);
}

TEST_CASE("tune golden: the shipped golden run is reproduced exactly (portable build)") {
  if (std::strcmp(VSSGA_FLAVOUR_NAME, "portable") != 0) {
    MESSAGE("golden files hold portable-flavour bits; skipped in the native flavour");
    return;
  }
  const std::filesystem::path golden = std::filesystem::path(VSSGA_GOLDEN_DIR) / "small";
  const app::TuneConfig config = app::parse_tune_config(test::file_text(golden / "config.toml"),
                                                        (golden / "config.toml").string());
  test::ScratchDir scratch("golden");
  REQUIRE(run(config, scratch.path(), 2) == 0);
  int checked = 0;
  for (const std::string& f : test::files_under(golden / "expected")) {
    INFO("golden file " << f);
    CHECK(test::file_text(golden / "expected" / f) == test::file_text(scratch.path() / f));
    ++checked;
  }
  CHECK(checked >= 4);
}
