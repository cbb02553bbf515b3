// best.json: one writer, one reader; the text read and written again is the same bytes.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "app_test_support.hpp"
#include "vssga/app/tune/best_record.hpp"
#include "vssga/core/error.hpp"

namespace {

using namespace vssga;

std::string golden_best() {
  return test::file_text(std::filesystem::path(VSSGA_GOLDEN_DIR) / "small" / "expected" / "case1" /
                         "best.json");
}

}  // namespace

TEST_CASE("best.json: a golden file read and written again is the same text") {
  const std::string text = golden_best();
  const app::BestRecord best = app::parse_best_record(text, "best.json");
  CHECK(best.case_number == 1);
  CHECK(best.kv.size() == 6);
  CHECK(best.point().size() == 12);
  CHECK(best.algorithm == app::kVssGaAlgorithm);
  CHECK(app::best_json_text(best) == text);

  app::BestRecord baseline = best;
  baseline.algorithm = "de";
  baseline.baseline = {{"pagmo_version", "2.19"}, {"algorithm", "DE"}};
  const std::string baseline_text = app::best_json_text(baseline);
  CHECK(baseline_text.find("\"vss\"") == std::string::npos);
  const app::BestRecord again = app::parse_best_record(baseline_text, "best.json");
  CHECK(again.algorithm == "de");
  CHECK(again.baseline == baseline.baseline);
  CHECK(app::best_json_text(again) == baseline_text);
}

TEST_CASE("best.json: a missing key, a wrong type and bad JSON are refused naming file and key") {
  std::string text = golden_best();
  const auto without = [&](const std::string& line) {
    std::string edited = text;
    edited.erase(edited.find(line), line.size());
    return edited;
  };
  CHECK_THROWS_WITH_AS((void)app::parse_best_record(without("  \"cache_hits\": 9,\n"), "b.json"),
                       "b.json key cache_hits: expected an integer >= 0, found none",
                       core::InputError);
  std::string typed = text;
  typed.replace(typed.find("\"Ev\": "), 6, "\"Ev\": \"x\", \"was\": ");
  CHECK_THROWS_WITH_AS((void)app::parse_best_record(typed, "b.json"),
                       "b.json key Ev: expected a number, found string", core::InputError);
  std::string negative = text;
  negative.replace(negative.find("\"evaluations\": 207"), 18, "\"evaluations\": -1");
  CHECK_THROWS_WITH_AS((void)app::parse_best_record(negative, "b.json"),
                       "b.json key evaluations: expected an integer >= 0, found number",
                       core::InputError);
  CHECK_THROWS_AS((void)app::parse_best_record("{\"case\": ", "b.json"), core::InputError);
  CHECK_THROWS_WITH_AS((void)app::parse_best_record("[1]", "b.json"),
                       "b.json: expected a best.json written by vssga tune (a JSON object), "
                       "found array",
                       core::InputError);
}
