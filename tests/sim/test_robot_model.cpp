// The built-in PUMA 560 equals sim/data/puma560.json, and the robot-file loader names the field
// of every defect it refuses.
#include <doctest/doctest.h>

#include "test_support.hpp"
#include "vssga/core/error.hpp"
#include "vssga/sim/puma560.hpp"
#include "vssga/sim/robot_json.hpp"

namespace {

using namespace vssga;
using nlohmann::json;

json puma_document() {
  return json::parse(test::read_text_file(test::robot_file_path()));
}

std::string load_error(const json& document) {
  try {
    (void)sim::robot_model_from_json(document.dump());
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("robot model: built-in PUMA 560 equals sim/data/puma560.json exactly") {
  const sim::RobotModel loaded = sim::robot_model_from_json(puma_document().dump());
  const sim::RobotModel& builtin = sim::puma560();
  for (std::size_t j = 0; j < sim::kJointCount; ++j) {
    INFO("link " << j);
    const sim::LinkParameters& a = loaded.link(j);
    const sim::LinkParameters& b = builtin.link(j);
    CHECK(a.a_m == b.a_m);
    CHECK(a.alpha_rad == b.alpha_rad);
    CHECK(a.d_m == b.d_m);
    CHECK(a.offset_rad == b.offset_rad);
    CHECK(a.mass_kg == b.mass_kg);
    CHECK(a.com_m == b.com_m);
    CHECK(a.inertia_kgm2 == b.inertia_kgm2);
    CHECK(a.motor_inertia_kgm2 == b.motor_inertia_kgm2);
    CHECK(a.gear_ratio == b.gear_ratio);
    CHECK(a.viscous_friction_nms == b.viscous_friction_nms);
    CHECK(a.coulomb_positive_nm == b.coulomb_positive_nm);
    CHECK(a.coulomb_negative_nm == b.coulomb_negative_nm);
    CHECK(a.q_min_rad == b.q_min_rad);
    CHECK(a.q_max_rad == b.q_max_rad);
  }
  CHECK(loaded.gravity_mps2() == builtin.gravity_mps2());
}

TEST_CASE("robot model: joint-side actuator terms match the derived values of the JSON") {
  const json doc = puma_document();
  for (std::size_t j = 0; j < sim::kJointCount; ++j) {
    const json& derived = doc["links"][j]["derived"];
    const sim::JointActuator& act = sim::puma560().actuator(j);
    CHECK(act.armature_kgm2 ==
          doctest::Approx(derived["motor_inertia_joint_side_Jm_G2"].get<double>()).epsilon(1e-12));
    CHECK(act.viscous_nms ==
          doctest::Approx(derived["viscous_joint_side_B_G2"].get<double>()).epsilon(1e-12));
    CHECK(act.coulomb_positive_nm ==
          doctest::Approx(derived["coulomb_joint_side_pos_absG_Tc_pos"].get<double>())
              .epsilon(1e-12));
    CHECK(act.coulomb_negative_nm ==
          doctest::Approx(derived["coulomb_joint_side_neg_absG_Tc_neg"].get<double>())
              .epsilon(1e-12));
  }
}

TEST_CASE("robot file: a missing field is named") {
  json doc = puma_document();
  doc["links"][2].erase("m");
  CHECK(load_error(doc) == "links[2].m: expected a value, found nothing (the field is missing)");
}

TEST_CASE("robot file: a wrong-typed field is named") {
  json doc = puma_document();
  doc["links"][1]["a"] = "long";
  CHECK(load_error(doc) == "links[1].a: expected a number, found a string (\"long\")");
}

TEST_CASE("robot file: 5 or 7 links are refused") {
  json doc = puma_document();
  doc["links"].erase(5);
  CHECK(load_error(doc) == "links: expected an array of exactly 6 links, found 5 links");
  doc = puma_document();
  doc["links"].push_back(doc["links"][5]);
  CHECK(load_error(doc) == "links: expected an array of exactly 6 links, found 7 links");
}

TEST_CASE("robot file: negative mass is refused") {
  json doc = puma_document();
  doc["links"][3]["m"] = -1.0;
  CHECK(load_error(doc) == "links[3].m (joint 4): expected a mass >= 0 kg, found -1");
}

TEST_CASE("robot file: asymmetric inertia is refused") {
  json doc = puma_document();
  doc["links"][1]["I"][0][1] = 0.01;
  CHECK(load_error(doc).starts_with("links[1].I (joint 2): expected a symmetric 3x3 inertia"));
}

TEST_CASE("robot file: inertia that is not positive semi-definite is refused") {
  json doc = puma_document();
  doc["links"][1]["I"][2][2] = -0.5;
  CHECK(load_error(doc).starts_with(
      "links[1].I (joint 2): expected a positive semi-definite inertia tensor, found smallest "
      "eigenvalue -0.5"));
}

TEST_CASE("robot file: qlim with lower >= upper is refused") {
  json doc = puma_document();
  doc["links"][0]["qlim"] = {1.0, 1.0};
  CHECK(load_error(doc) ==
        "links[0].qlim (joint 1): expected lower limit < upper limit, found [1, 1]");
}

TEST_CASE("robot file: malformed JSON is refused with the parser's position") {
  const std::string error = [] {
    try {
      (void)sim::robot_model_from_json("{\"links\": [");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  }();
  CHECK(error.starts_with("robot file: expected valid JSON, found "));
  CHECK(error.find("parse error") != std::string::npos);
}

TEST_CASE("robot file: a non-revolute joint is refused") {
  json doc = puma_document();
  doc["links"][4]["joint_type"] = "prismatic";
  CHECK(
      load_error(doc) ==
      "links[4].joint_type: expected \"revolute\" (the only supported joint), found \"prismatic\"");
}

TEST_CASE("robot model: model error scales masses and inertias and adds a payload") {
  const sim::RobotModel& exact = sim::puma560();
  const sim::RobotModel scaled = exact.with_model_error(1.1, 0.9, 0.0);
  CHECK(scaled.link(1).mass_kg == doctest::Approx(17.4 * 1.1));
  CHECK(scaled.link(1).inertia_kgm2(0, 0) == doctest::Approx(0.13 * 0.9));
  const sim::RobotModel loaded = exact.with_model_error(1.0, 1.0, 2.0);
  CHECK(loaded.link(5).mass_kg == doctest::Approx(2.09));
  // COM moves towards the tool origin (frame-6 origin): 0.09 * 0.032 / 2.09.
  CHECK(loaded.link(5).com_m.z() == doctest::Approx(0.09 * 0.032 / 2.09));
  CHECK_THROWS_WITH_AS((void)exact.with_model_error(0.0, 1.0, 0.0),
                       "model_error.mass_scale: expected a finite factor > 0, found 0",
                       core::InputError);
}
