// Output directories: a default name is made unique by mkdir, so runs that start at once, or a
// directory of that name left from before, never make two runs share one.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "app_test_support.hpp"
#include "vssga/app/io/output_directory.hpp"
#include "vssga/core/error.hpp"

namespace fs = std::filesystem;
using namespace vssga;

TEST_CASE("output directory: a name that is taken gets the next free suffix, atomically") {
  test::ScratchDir scratch("unique-directory");
  const fs::path runs = scratch.path() / "runs";
  // Taken before: by an earlier run, and by an empty directory someone made.
  fs::create_directories(runs / "20260101-120000");
  fs::create_directories(runs / "20260101-120000-2");
  CHECK(app::create_unique_directory(runs, "20260101-120000", "--out") ==
        runs / "20260101-120000-3");
  // Sixteen at once: sixteen directories.
  std::vector<fs::path> made(16);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < made.size(); ++i) {
    threads.emplace_back(
        [&, i] { made[i] = app::create_unique_directory(runs, "20260101-130000", "--out"); });
  }
  for (std::thread& t : threads) t.join();
  CHECK(std::set<fs::path>(made.begin(), made.end()).size() == made.size());
  // A parent that cannot hold directories is named.
  const fs::path file = scratch.path() / "file";
  { std::ofstream(file) << "x"; }
  CHECK_THROWS_WITH_AS((void)app::create_unique_directory(file, "a", "--out"),
                       doctest::Contains("--out: expected a directory that can be created"),
                       core::InputError);
}
