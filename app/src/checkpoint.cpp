#include "checkpoint.hpp"

#include <fmt/format.h>

#include <bit>
#include <nlohmann/json.hpp>

#include "robot_source.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "vssga-checkpoint-1";

// Doubles travel as the hex of their bit patterns: exact, and NaN-proof.
std::string bits_of(double v) { return fmt::format("{:016x}", std::bit_cast<std::uint64_t>(v)); }
double double_of(const json& j) {
  return std::bit_cast<double>(static_cast<std::uint64_t>(std::stoull(j.get<std::string>(), nullptr, 16)));
}
json doubles(std::span<const double> values) {
  json out = json::array();
  for (const double v : values) out.push_back(bits_of(v));
  return out;
}
std::vector<double> doubles_of(const json& j) {
  std::vector<double> out;
  for (const json& v : j) out.push_back(double_of(v));
  return out;
}

json space_to_json(const ga::SearchSpace& space) {
  json lo = json::array(), hi = json::array();
  for (const ga::Interval& i : space.intervals()) {
    lo.push_back(bits_of(i.lo));
    hi.push_back(bits_of(i.hi));
  }
  return {{"lo", lo}, {"hi", hi}, {"bits", std::vector<int>(space.bits().begin(), space.bits().end())}};
}
ga::SearchSpace space_of(const json& j) {
  std::vector<ga::Interval> intervals;
  for (std::size_t i = 0; i < j.at("lo").size(); ++i) {
    intervals.push_back({double_of(j.at("lo")[i]), double_of(j.at("hi")[i])});
  }
  return ga::SearchSpace(intervals, j.at("bits").get<std::vector<int>>());
}

json result_to_json(const core::EvaluationResult& r) { return {bits_of(r.cost), r.penalized}; }
core::EvaluationResult result_of(const json& j) { return {double_of(j.at(0)), j.at(1).get<bool>()}; }

int state_number(ga::VssState s) { return s == ga::VssState::Normal ? 0 : 1; }
ga::VssState state_of(const json& j) { return j.get<int>() == 0 ? ga::VssState::Normal : ga::VssState::Narrowed; }

json state_to_json(const ga::GaState& s) {
  json population = json::array();
  for (const ga::Individual& ind : s.population) {
    population.push_back({{"genome", ind.genome.to_string()}, {"x", doubles(ind.x)},
                          {"result", result_to_json(ind.result)}});
  }
  json cache = json::array();
  for (const auto& [key, result] : s.cache) {
    json k = json::array();
    for (const std::uint64_t word : key) k.push_back(fmt::format("{:016x}", word));
    cache.push_back({k, result_to_json(result)});
  }
  json history = json::array();
  for (const ga::GenerationRecord& r : s.history) {
    history.push_back({{"generation", r.generation}, {"best_cost", bits_of(r.best_cost)},
                       {"best_x", doubles(r.best_x)}, {"pop_best", bits_of(r.pop_best)},
                       {"pop_mean", bits_of(r.pop_mean)}, {"pop_median", bits_of(r.pop_median)},
                       {"pop_worst", bits_of(r.pop_worst)}, {"vss_state", state_number(r.vss_state)},
                       {"space", space_to_json(r.space)}, {"evaluations", r.evaluations},
                       {"cache_hits", r.cache_hits}, {"penalized", r.penalized},
                       {"wall_time_s", bits_of(r.wall_time_s)}});
  }
  json transitions = json::array();
  for (const ga::Transition& t : s.transitions) {
    transitions.push_back({{"generation", t.generation}, {"from", state_number(t.from)},
                           {"to", state_number(t.to)}, {"space_after", space_to_json(t.space_after)}});
  }
  return {{"next_generation", s.next_generation},
          {"population", population},
          {"space", space_to_json(s.space)},
          {"stagnation",
           {{"state", state_number(s.stagnation.state)},
            {"stagnant_generations", s.stagnation.stagnant_generations},
            {"narrowed_generations", s.stagnation.narrowed_generations},
            {"reference_best_cost", bits_of(s.stagnation.reference_best_cost)}}},
          {"best",
           {{"x", doubles(s.best.x)}, {"result", result_to_json(s.best.result)},
            {"generation", s.best.generation}}},
          {"cache", cache},
          {"evaluations", s.evaluations},
          {"cache_hits", s.cache_hits},
          {"penalized", s.penalized},
          {"history", history},
          {"transitions", transitions}};
}

ga::GaState state_of_json(const json& j) {
  ga::GaState s;
  s.next_generation = j.at("next_generation").get<int>();
  for (const json& ind : j.at("population")) {
    s.population.push_back({ga::Genome::from_string(ind.at("genome").get<std::string>()),
                            doubles_of(ind.at("x")), result_of(ind.at("result"))});
  }
  s.space = space_of(j.at("space"));
  const json& st = j.at("stagnation");
  s.stagnation = {state_of(st.at("state")), st.at("stagnant_generations").get<int>(),
                  st.at("narrowed_generations").get<int>(), double_of(st.at("reference_best_cost"))};
  s.best = {doubles_of(j.at("best").at("x")), result_of(j.at("best").at("result")),
            j.at("best").at("generation").get<int>()};
  for (const json& entry : j.at("cache")) {
    ga::CacheKey key;
    for (const json& w : entry.at(0)) key.push_back(std::stoull(w.get<std::string>(), nullptr, 16));
    s.cache.emplace(std::move(key), result_of(entry.at(1)));
  }
  s.evaluations = j.at("evaluations").get<std::size_t>();
  s.cache_hits = j.at("cache_hits").get<std::size_t>();
  s.penalized = j.at("penalized").get<std::size_t>();
  for (const json& r : j.at("history")) {
    ga::GenerationRecord g;
    g.generation = r.at("generation").get<int>();
    g.best_cost = double_of(r.at("best_cost"));
    g.best_x = doubles_of(r.at("best_x"));
    g.pop_best = double_of(r.at("pop_best"));
    g.pop_mean = double_of(r.at("pop_mean"));
    g.pop_median = double_of(r.at("pop_median"));
    g.pop_worst = double_of(r.at("pop_worst"));
    g.vss_state = state_of(r.at("vss_state"));
    g.space = space_of(r.at("space"));
    g.evaluations = r.at("evaluations").get<std::size_t>();
    g.cache_hits = r.at("cache_hits").get<std::size_t>();
    g.penalized = r.at("penalized").get<std::size_t>();
    g.wall_time_s = double_of(r.at("wall_time_s"));
    s.history.push_back(std::move(g));
  }
  for (const json& t : j.at("transitions")) {
    s.transitions.push_back({t.at("generation").get<int>(), state_of(t.at("from")),
                             state_of(t.at("to")), space_of(t.at("space_after"))});
  }
  return s;
}

std::string checksum(const std::string& text) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  return fmt::format("{:016x}", hash);
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const ga::GaState& state,
                      const std::string& config_hash) {
  const std::string body = state_to_json(state).dump();
  const json header = {{"format", kFormat}, {"version", VSSGA_VERSION_STRING},
                       {"config_hash", config_hash}, {"checksum", checksum(body)}};
  // Line 1: the header; line 2: the state, whose checksum the header holds.
  core::write_file_atomically(path, header.dump() + "\n" + body + "\n");
}

ga::GaState read_checkpoint(const std::filesystem::path& path, const std::string& config_hash) {
  const std::string name = fmt::format("checkpoint {}", path.string());
  const std::string text = read_text_file(path.string(), "--resume");
  const std::size_t newline = text.find('\n');
  if (newline == std::string::npos) throw core::InputError(name, "a header line and a state line", "one line (truncated?)");
  std::string body = text.substr(newline + 1);
  if (!body.empty() && body.back() == '\n') body.pop_back();
  json header;
  try {
    header = json::parse(text.substr(0, newline));
  } catch (const json::exception& e) {
    throw core::InputError(name, "a JSON header", e.what());
  }
  if (header.value("format", "") != kFormat) {
    throw core::InputError(name, fmt::format("format {}", kFormat), header.value("format", "none"));
  }
  if (header.value("version", "") != VSSGA_VERSION_STRING) {
    throw core::InputError(name, fmt::format("a checkpoint of version {}", VSSGA_VERSION_STRING),
                           header.value("version", "none"));
  }
  if (header.value("config_hash", "") != config_hash) {
    throw core::InputError(name, fmt::format("a checkpoint of this configuration (hash {})", config_hash),
                           fmt::format("hash {}", header.value("config_hash", "none")));
  }
  if (header.value("checksum", "") != checksum(body)) {
    throw core::InputError(name, fmt::format("checksum {}", header.value("checksum", "none")),
                           fmt::format("{} (the file is truncated or corrupted)", checksum(body)));
  }
  try {
    return state_of_json(json::parse(body));
  } catch (const std::exception& e) {
    throw core::InputError(name, "a complete GA state", e.what());
  }
}

}  // namespace vssga::app
