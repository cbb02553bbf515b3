// Numbers typed on the command line (docs/RELIABILITY.md section 10): one rule, decimal only,
// applied to every numeric option, and what a refused or accepted value becomes. The refusals
// themselves are entries of the catalogue (test_cli_inputs.cpp, append_number_inputs).
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "cli_driver.hpp"

namespace fs = std::filesystem;
using vssga::test::RunResult;
using vssga::test::TempTree;

TEST_CASE("numbers: a leading zero is decimal on every command (CLI11 alone read 010 as 8)") {
  const RunResult seed = vssga::test::run_vssga({"tune", "--seed", "010", "--print-config"});
  REQUIRE_MESSAGE(seed.status == 0, seed.err);
  CHECK(seed.out.find("seed = 10\n") != std::string::npos);
  const RunResult population =
      vssga::test::run_vssga({"tune", "--population", "+012", "--print-config"});
  REQUIRE_MESSAGE(population.status == 0, population.err);
  CHECK(population.out.find("population = 12\n") != std::string::npos);
}

TEST_CASE("numbers: the sweep's closing line counts its runs in words that agree") {
  TempTree dir("numbers-sweep-line");
  const fs::path spec = dir.write("s.toml",
                                  "[base.ga]\npopulation = 8\ngenerations = 1\nelites = 2\n"
                                  "[base.trajectory]\ntotal_time_s = 0.5\nramp_time_s = 0.125\n"
                                  "[axes]\ncase = [1]\n");
  const RunResult r = vssga::test::run_vssga({"sweep", "--config", spec.string(), "--out",
                                              (dir.path() / "out").string(), "--threads", "1"});
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK(r.err.find("sweep: 1 run finished, 1 by this command, in ") != std::string::npos);
  const RunResult again = vssga::test::run_vssga(
      {"sweep", "--config", spec.string(), "--out", (dir.path() / "out").string(), "--jobs", "+1"});
  REQUIRE_MESSAGE(again.status == 0, again.err);
  CHECK(again.err.find("sweep: 1 run finished, 0 by this command, in ") != std::string::npos);
}
