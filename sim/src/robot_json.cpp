#include "vssga/sim/robot_json.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "vssga/core/error.hpp"

namespace vssga::sim {
namespace {

using core::InputError;
using nlohmann::json;

/// "an array", "a number", ...: the kind of a value, with its article.
std::string kind_of(const json& value) {
  const std::string name = value.type_name();
  return (name == "array" || name == "object" ? "an " : "a ") + name;
}

/// A short description of a value for an error message. Never dump() a container: a hostile
/// file can nest arrays a million deep (dump recurses) or hold megabytes.
std::string describe(const json& value) {
  const auto plural = [](std::size_t n) { return n == 1 ? "" : "s"; };
  if (value.is_array())
    return fmt::format("an array of {} item{}", value.size(), plural(value.size()));
  if (value.is_object())
    return fmt::format("an object of {} key{}", value.size(), plural(value.size()));
  return fmt::format("{} ({})", kind_of(value), value.dump());  // a scalar: short, flat
}

/// A scalar as written in the file ("prismatic" with its quotes); a container described.
std::string brief(const json& value) {
  return value.is_structured() ? describe(value) : value.dump();
}

const json& require(const json& object, const char* key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) {
    throw InputError(path, "a value", "nothing (the field is missing)");
  }
  return *it;
}

double number_at(const json& value, const std::string& path) {
  if (!value.is_number()) {
    throw InputError(path, "a number", describe(value));
  }
  return value.get<double>();
}

double number_field(const json& object, const char* key, const std::string& path) {
  return number_at(require(object, key, path), path);
}

template <int N>
Eigen::Matrix<double, N, 1> vector_at(const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != static_cast<std::size_t>(N)) {
    throw InputError(
        path, fmt::format("an array of {} numbers", N),
        value.is_array() ? fmt::format("an array of {}", value.size()) : describe(value));
  }
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = number_at(value[i], fmt::format("{}[{}]", path, i));
  return out;
}

template <int N>
Eigen::Matrix<double, N, N> matrix_at(const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != static_cast<std::size_t>(N)) {
    throw InputError(path, fmt::format("a {}x{} array of rows", N, N),
                     value.is_array() ? fmt::format("{} rows", value.size()) : describe(value));
  }
  Eigen::Matrix<double, N, N> out;
  for (int r = 0; r < N; ++r) {
    out.row(r) = vector_at<N>(value[r], fmt::format("{}[{}]", path, r)).transpose();
  }
  return out;
}

LinkParameters parse_link(const json& value, std::size_t j) {
  const std::string base = fmt::format("links[{}]", j);
  if (!value.is_object()) {
    throw InputError(base, "an object", describe(value));
  }
  const auto path = [&](const char* key) { return fmt::format("{}.{}", base, key); };
  if (const auto it = value.find("joint_type"); it != value.end()) {
    if (!it->is_string() || it->get<std::string>() != "revolute") {
      throw InputError(path("joint_type"), "\"revolute\" (the only supported joint)", brief(*it));
    }
  }
  LinkParameters p;
  p.a_m = number_field(value, "a", path("a"));
  p.alpha_rad = number_field(value, "alpha", path("alpha"));
  p.d_m = number_field(value, "d", path("d"));
  if (const auto it = value.find("offset"); it != value.end()) {
    p.offset_rad = number_at(*it, path("offset"));
  }
  p.mass_kg = number_field(value, "m", path("m"));
  p.com_m = vector_at<3>(require(value, "r", path("r")), path("r"));
  p.inertia_kgm2 = matrix_at<3>(require(value, "I", path("I")), path("I"));
  p.motor_inertia_kgm2 = number_field(value, "Jm", path("Jm"));
  p.gear_ratio = number_field(value, "G", path("G"));
  p.viscous_friction_nms = number_field(value, "B", path("B"));
  p.coulomb_positive_nm = number_field(value, "Tc_pos", path("Tc_pos"));
  p.coulomb_negative_nm = number_field(value, "Tc_neg", path("Tc_neg"));
  const Eigen::Vector2d qlim = vector_at<2>(require(value, "qlim", path("qlim")), path("qlim"));
  p.q_min_rad = qlim[0];
  p.q_max_rad = qlim[1];
  return p;
}

}  // namespace

RobotModel robot_model_from_json(std::string_view json_text) {
  json document;
  try {
    document = json::parse(json_text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw InputError("robot file", "valid JSON", e.what());
  }
  if (!document.is_object()) {
    throw InputError("robot file", "a JSON object", describe(document));
  }
  std::string name = "robot";
  if (const auto it = document.find("name"); it != document.end()) {
    if (!it->is_string()) throw InputError("name", "a string", brief(*it));
    name = it->get<std::string>();
  }
  const json& links = require(document, "links", "links");
  if (!links.is_array() || links.size() != kJointCount) {
    throw InputError("links", "an array of exactly 6 links",
                     links.is_array() ? fmt::format("{} links", links.size()) : describe(links));
  }
  std::array<LinkParameters, kJointCount> parameters;
  for (std::size_t j = 0; j < kJointCount; ++j) parameters[j] = parse_link(links[j], j);

  Vector3 gravity(0, 0, -9.81);
  if (const auto it = document.find("gravity"); it != document.end()) {
    const std::string path = "gravity.physical_acceleration_of_gravity_in_base_frame";
    if (!it->is_object()) throw InputError("gravity", "an object", brief(*it));
    gravity =
        vector_at<3>(require(*it, "physical_acceleration_of_gravity_in_base_frame", path), path);
  }
  Matrix4 tool = Matrix4::Identity();
  if (const auto it = document.find("tool"); it != document.end()) {
    tool = matrix_at<4>(*it, "tool");
  }
  return RobotModel(std::move(name), parameters, gravity, tool);
}

}  // namespace vssga::sim
