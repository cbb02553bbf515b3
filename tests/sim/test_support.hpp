#pragma once
/// Shared helpers of the sim tests: the robot file and reference data of the project, deterministic
/// random states, and tolerance checks that print the offending entry.

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "vssga/sim/robot_model.hpp"

namespace vssga::test {

inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// The project's PUMA 560 robot file (sim/data/puma560.json).
inline std::string robot_file_path() {
  return VSSGA_ROBOT_FILE;
}

/// A file of the independent reference data (tests/data/).
inline std::string reference_path(const std::string& name) {
  return std::string(VSSGA_REFERENCE_DIR) + "/" + name;
}

/// SplitMix64: a tiny deterministic generator for test states (no std distributions).
class TestRng {
 public:
  explicit TestRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
  sim::JointVector joint_vector(double lo, double hi) {
    sim::JointVector v;
    for (int i = 0; i < 6; ++i) v[i] = uniform(lo, hi);
    return v;
  }
  sim::JointVector within_limits(const sim::RobotModel& model) {
    sim::JointVector v;
    for (int i = 0; i < 6; ++i) {
      const auto& link = model.link(static_cast<std::size_t>(i));
      v[i] = uniform(link.q_min_rad, link.q_max_rad);
    }
    return v;
  }

 private:
  std::uint64_t state_;
};

/// |actual - expected| <= tol * max(1, |expected|): absolute near zero, relative when larger.
template <typename A, typename B>
void check_close(const A& actual, const B& expected, double tol, const std::string& what) {
  REQUIRE(actual.rows() == expected.rows());
  REQUIRE(actual.cols() == expected.cols());
  for (Eigen::Index r = 0; r < actual.rows(); ++r) {
    for (Eigen::Index c = 0; c < actual.cols(); ++c) {
      const double a = actual(r, c);
      const double e = expected(r, c);
      const double bound = tol * std::max(1.0, std::abs(e));
      INFO(what << "(" << r << "," << c << "): actual " << a << ", expected " << e);
      CHECK(std::abs(a - e) <= bound);
    }
  }
}

}  // namespace vssga::test
