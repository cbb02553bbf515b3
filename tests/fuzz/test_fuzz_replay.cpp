// Replays the fuzz corpus and every input that once crashed a target (regressions/), in the
// normal build and under the sanitizers: a fixed bug stays fixed without clang or libFuzzer.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_targets.hpp"

namespace {

namespace fs = std::filesystem;

using Target = int (*)(const std::uint8_t*, std::size_t);

int replay(const char* name, Target target) {
  int inputs = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(VSSGA_FUZZ_DIR) / kind / name;
    if (!fs::is_directory(dir)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file() && entry.path().filename() != "README.md")
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      std::ifstream in(file, std::ios::binary);
      std::ostringstream buffer;
      buffer << in.rdbuf();
      const std::string data = buffer.str();
      INFO("input " << file.string());
      CHECK(target(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()) == 0);
      ++inputs;
    }
  }
  return inputs;
}

}  // namespace

TEST_CASE("fuzz replay: tune_config") {
  CHECK(replay("tune_config", vssga::fuzz::tune_config) >= 5);
}
TEST_CASE("fuzz replay: robot_file") {
  CHECK(replay("robot_file", vssga::fuzz::robot_file) >= 5);
}
TEST_CASE("fuzz replay: checkpoint") {
  CHECK(replay("checkpoint", vssga::fuzz::checkpoint) >= 3);
}
TEST_CASE("fuzz replay: cli_values") {
  CHECK(replay("cli_values", vssga::fuzz::cli_values) >= 5);
}
