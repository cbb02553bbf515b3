#include "vssga/app/tune/checkpoint.hpp"

#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "vssga/app/io/fnv1a.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/tune/robot_source.hpp"
#include "vssga/core/atomic_file.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

using nlohmann::json;
// 2: the evaluation cache as one string of fixed-width records (1: an array of arrays).
// Format 3: the header names the case (a checkpoint copied to another case is refused).
constexpr const char* kFormat = "vssga-checkpoint-3";
// A pagmo baseline's checkpoint adds this member (CheckpointContents::baseline_state); the
// format stays 3, as every checkpoint of format 3 still reads (the member is optional).
constexpr const char* kBaselineField = "baseline";

// Doubles travel as the hex of their bit patterns: exact, and NaN-proof.
std::string bits_of(double v) {
  return fmt::format("{:016x}", std::bit_cast<std::uint64_t>(v));
}

/// 16 hex digits exactly (what bits_of writes); anything else is refused.
std::uint64_t word_of(const json& j) {
  const std::string& text = j.get_ref<const std::string&>();
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
  if (text.size() != 16 || error != std::errc() || end != text.data() + text.size()) {
    throw std::invalid_argument(fmt::format("expected 16 hex digits, found \"{}\"", text));
  }
  return value;
}
double double_of(const json& j) {
  return std::bit_cast<double>(word_of(j));
}

// Integers are read only from JSON integers within range: nlohmann's get<int>() of a float
// (or of 1e300) is a cast with undefined behaviour.
int int_of(const json& j) {
  if (!j.is_number_integer())
    throw std::invalid_argument(fmt::format("expected an integer, found {}", j.type_name()));
  const std::int64_t v = j.get<std::int64_t>();
  if (v < INT32_MIN || v > INT32_MAX)
    throw std::invalid_argument(fmt::format("integer {} out of range", v));
  return static_cast<int>(v);
}
std::size_t count_of(const json& j) {
  if (!j.is_number_unsigned())
    throw std::invalid_argument(fmt::format("expected a count, found {}", j.type_name()));
  return j.get<std::size_t>();
}
const json& array_at(const json& j, const char* key) {
  const json& a = j.at(key);
  if (!a.is_array())
    throw std::invalid_argument(
        fmt::format("\"{}\": expected an array, found {}", key, a.type_name()));
  return a;
}
json doubles(std::span<const double> values) {
  json out = json::array();
  for (const double v : values) out.push_back(bits_of(v));
  return out;
}
std::vector<double> doubles_of(const json& j) {
  if (!j.is_array())
    throw std::invalid_argument(fmt::format("expected an array, found {}", j.type_name()));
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
  return {
      {"lo", lo}, {"hi", hi}, {"bits", std::vector<int>(space.bits().begin(), space.bits().end())}};
}
ga::SearchSpace space_of(const json& j) {
  const json& lo = array_at(j, "lo");
  const json& hi = array_at(j, "hi");
  const json& bits_json = array_at(j, "bits");
  if (lo.size() != hi.size()) throw std::invalid_argument("space: lo and hi differ in length");
  std::vector<ga::Interval> intervals;
  for (std::size_t i = 0; i < lo.size(); ++i)
    intervals.push_back({double_of(lo.at(i)), double_of(hi.at(i))});
  std::vector<int> bits;
  for (const json& b : bits_json) bits.push_back(int_of(b));
  return ga::SearchSpace(intervals, bits);
}

json result_to_json(const core::EvaluationResult& r) {
  return {bits_of(r.cost), r.penalized};
}
core::EvaluationResult result_of(const json& j) {
  if (!j.is_array() || j.size() != 2) throw std::invalid_argument("a result is [cost, penalized]");
  return {double_of(j.at(0)), j.at(1).get<bool>()};
}

int state_number(ga::VssState s) {
  return s == ga::VssState::Normal ? 0 : 1;
}
ga::VssState state_of(const json& j) {
  const int v = int_of(j);
  if (v != 0 && v != 1)
    throw std::invalid_argument(fmt::format("VSS state {} (expected 0 or 1)", v));
  return v == 0 ? ga::VssState::Normal : ga::VssState::Narrowed;
}

// The evaluation cache is most of a checkpoint (about 20 000 points by the end of a default
// run) and is rewritten at every checkpoint (at most every 2 s), so it is not a JSON array of
// strings (168 ms to build and dump at 20 000 entries: 8 % of a whole run) but one string of
// fixed-width records, each the hex of the key's words, then of the cost, then '0' or '1' for
// `penalized`, encoded by hand (bench/bench_checkpoint.cpp has the figures).
constexpr int kMaxCacheDimension = 1 << 16;

/// The length of the cache's keys (all equal: the problem's dimension; append_cache_text checks).
int cache_dimension(const ga::EvaluationCache& cache) {
  return cache.empty() ? 0 : static_cast<int>(cache.begin()->first.size());
}

void append_hex(std::string& out, std::uint64_t word) {
  static constexpr char kDigits[] = "0123456789abcdef";
  char text[16];
  for (int i = 15; i >= 0; --i, word >>= 4) text[i] = kDigits[word & 0xf];
  out.append(text, sizeof text);
}

/// Appends the cache's records to `out` (see above).
void append_cache_text(std::string& out, const ga::EvaluationCache& cache, int dimension) {
  out.reserve(out.size() + cache.size() * (static_cast<std::size_t>(dimension + 1) * 16 + 1));
  for (const auto& [key, result] : cache) {
    if (key.size() != static_cast<std::size_t>(dimension))
      throw std::logic_error("checkpoint: cache keys differ in length");
    for (const std::uint64_t word : key) append_hex(out, word);
    append_hex(out, std::bit_cast<std::uint64_t>(result.cost));
    out.push_back(result.penalized ? '1' : '0');
  }
}

std::uint64_t word_of_text(std::string_view text) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw std::invalid_argument(fmt::format("cache: expected 16 hex digits, found \"{}\"", text));
  }
  return value;
}

ga::EvaluationCache cache_of_text(std::string_view text, int dimension) {
  if (dimension < 0 || dimension > kMaxCacheDimension) {
    throw std::invalid_argument(
        fmt::format("cache_dimension {} outside 0..{}", dimension, kMaxCacheDimension));
  }
  ga::EvaluationCache cache;
  if (dimension == 0) {
    if (!text.empty()) throw std::invalid_argument("cache: entries with cache_dimension 0");
    return cache;
  }
  const std::size_t record = static_cast<std::size_t>(dimension + 1) * 16 + 1;
  if (text.size() % record != 0) {
    throw std::invalid_argument(fmt::format(
        "cache: {} characters, not a whole number of {}-character records", text.size(), record));
  }
  for (std::size_t at = 0; at < text.size(); at += record) {
    ga::CacheKey key(static_cast<std::size_t>(dimension));
    for (std::size_t w = 0; w < key.size(); ++w)
      key[w] = word_of_text(text.substr(at + 16 * w, 16));
    const double cost = std::bit_cast<double>(word_of_text(text.substr(at + record - 17, 16)));
    const char flag = text[at + record - 1];
    if (flag != '0' && flag != '1') {
      throw std::invalid_argument(fmt::format("cache: penalized flag '{}', expected 0 or 1", flag));
    }
    // Written in key order: the hint makes reading linear; a repeated key is corruption.
    const std::size_t before = cache.size();
    cache.emplace_hint(cache.end(), std::move(key), core::EvaluationResult{cost, flag == '1'});
    if (cache.size() == before) throw std::invalid_argument("cache: a key appears twice");
  }
  return cache;
}

json state_to_json(const ga::GaState& s) {
  json population = json::array();
  for (const ga::Individual& ind : s.population) {
    population.push_back({{"genome", ind.genome.to_string()},
                          {"x", doubles(ind.x)},
                          {"result", result_to_json(ind.result)}});
  }
  json history = json::array();
  for (const ga::GenerationRecord& r : s.history) {
    history.push_back({{"generation", r.generation},
                       {"best_cost", bits_of(r.best_cost)},
                       {"best_x", doubles(r.best_x)},
                       {"pop_best", bits_of(r.pop_best)},
                       {"pop_mean", bits_of(r.pop_mean)},
                       {"pop_median", bits_of(r.pop_median)},
                       {"pop_worst", bits_of(r.pop_worst)},
                       {"vss_state", state_number(r.vss_state)},
                       {"space", space_to_json(r.space)},
                       {"evaluations", r.evaluations},
                       {"cache_hits", r.cache_hits},
                       {"penalized", r.penalized},
                       {"wall_time_s", bits_of(r.wall_time_s)}});
  }
  json transitions = json::array();
  for (const ga::Transition& t : s.transitions) {
    transitions.push_back({{"generation", t.generation},
                           {"from", state_number(t.from)},
                           {"to", state_number(t.to)},
                           {"space_after", space_to_json(t.space_after)}});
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
           {{"x", doubles(s.best.x)},
            {"result", result_to_json(s.best.result)},
            {"generation", s.best.generation}}},
          {"evaluations", s.evaluations},
          {"cache_hits", s.cache_hits},
          {"penalized", s.penalized},
          {"history", history},
          {"transitions", transitions}};
}

ga::GaState state_of_json(const json& j) {
  ga::GaState s;
  if (!j.is_object()) throw std::invalid_argument("the state is not a JSON object");
  s.next_generation = int_of(j.at("next_generation"));
  for (const json& ind : array_at(j, "population")) {
    s.population.push_back({ga::Genome::from_string(ind.at("genome").get<std::string>()),
                            doubles_of(ind.at("x")), result_of(ind.at("result"))});
  }
  s.space = space_of(j.at("space"));
  const json& st = j.at("stagnation");
  s.stagnation = {state_of(st.at("state")), int_of(st.at("stagnant_generations")),
                  int_of(st.at("narrowed_generations")), double_of(st.at("reference_best_cost"))};
  s.best = {doubles_of(j.at("best").at("x")), result_of(j.at("best").at("result")),
            int_of(j.at("best").at("generation"))};
  const json& cache = j.at("cache");
  if (!cache.is_string())
    throw std::invalid_argument(
        fmt::format("\"cache\": expected a string, found {}", cache.type_name()));
  s.cache = cache_of_text(cache.get_ref<const std::string&>(), int_of(j.at("cache_dimension")));
  s.evaluations = count_of(j.at("evaluations"));
  s.cache_hits = count_of(j.at("cache_hits"));
  s.penalized = count_of(j.at("penalized"));
  for (const json& r : array_at(j, "history")) {
    ga::GenerationRecord g;
    g.generation = int_of(r.at("generation"));
    g.best_cost = double_of(r.at("best_cost"));
    g.best_x = doubles_of(r.at("best_x"));
    g.pop_best = double_of(r.at("pop_best"));
    g.pop_mean = double_of(r.at("pop_mean"));
    g.pop_median = double_of(r.at("pop_median"));
    g.pop_worst = double_of(r.at("pop_worst"));
    g.vss_state = state_of(r.at("vss_state"));
    g.space = space_of(r.at("space"));
    g.evaluations = count_of(r.at("evaluations"));
    g.cache_hits = count_of(r.at("cache_hits"));
    g.penalized = count_of(r.at("penalized"));
    g.wall_time_s = double_of(r.at("wall_time_s"));
    s.history.push_back(std::move(g));
  }
  for (const json& t : array_at(j, "transitions")) {
    s.transitions.push_back({int_of(t.at("generation")), state_of(t.at("from")),
                             state_of(t.at("to")), space_of(t.at("space_after"))});
  }
  return s;
}

std::string header_line(std::string_view state_json, const CheckpointOwner& owner) {
  const json header = {{"format", kFormat},
                       {"version", VSSGA_VERSION_STRING},
                       {"config_hash", owner.config_hash},
                       {"case", owner.case_number},
                       {"checksum", fnv1a_64_hex(state_json)}};
  return header.dump() + '\n';
}

}  // namespace

// Line 1: the header; line 2: the state, whose checksum the header holds.
std::string checkpoint_file_text(std::string_view state_json, const CheckpointOwner& owner) {
  return fmt::format("{}{}\n", header_line(state_json, owner), state_json);
}

void write_checkpoint(const std::filesystem::path& path, const ga::GaState& state,
                      const CheckpointOwner& owner, std::string_view baseline_state) {
  // The state without its cache, then the cache spliced in as the object's last member: the
  // line stays one JSON object, and the bulk of it skips nlohmann's per-character escaping.
  const int dimension = cache_dimension(state.cache);
  json document = state_to_json(state);
  document["cache_dimension"] = dimension;
  // Only a baseline's checkpoint has the field: a VSS-GA checkpoint keeps its bytes.
  if (!baseline_state.empty()) document[kBaselineField] = std::string(baseline_state);
  std::string state_json = document.dump();
  state_json.pop_back();  // the object's closing brace
  state_json += ",\"cache\":\"";
  append_cache_text(state_json, state.cache, dimension);
  state_json += "\"}";
  const std::string header = header_line(state_json, owner);
  const std::string_view parts[] = {header, state_json, "\n"};
  core::write_file_atomically(path, parts);
}

CheckpointContents parse_checkpoint_contents(std::string_view text, const std::string& name,
                                             const CheckpointOwner& owner) {
  const std::string& config_hash = owner.config_hash;
  const std::size_t newline = text.find('\n');
  if (newline == std::string_view::npos) {
    throw core::InputError(name, "a header line and a state line", "one line (truncated?)");
  }
  std::string_view body = text.substr(newline + 1);
  if (!body.empty() && body.back() == '\n') body.remove_suffix(1);
  json header;
  try {
    header = json::parse(text.substr(0, newline));
  } catch (const json::exception& e) {
    throw core::InputError(name, "a JSON header", e.what());
  }
  // Missing or mistyped header fields read as "none" (json::value() would throw on them).
  const auto field = [&header](const char* key) -> std::string {
    if (!header.is_object()) return "none";
    const auto it = header.find(key);
    return it != header.end() && it->is_string() ? it->get<std::string>() : "none";
  };
  if (field("format") != kFormat) {
    throw core::InputError(name, fmt::format("format {}", kFormat), field("format"));
  }
  if (field("version") != VSSGA_VERSION_STRING) {
    throw core::InputError(name, fmt::format("a checkpoint of version {}", VSSGA_VERSION_STRING),
                           field("version"));
  }
  if (field("config_hash") != config_hash) {
    throw core::InputError(name,
                           fmt::format("a checkpoint of this configuration (hash {})", config_hash),
                           fmt::format("hash {}", field("config_hash")));
  }
  const json* case_field =
      header.is_object() && header.contains("case") ? &header["case"] : nullptr;
  if (case_field == nullptr || !case_field->is_number_integer() ||
      case_field->get<std::int64_t>() != owner.case_number) {
    throw core::InputError(
        name, fmt::format("a checkpoint of case {}", owner.case_number),
        case_field == nullptr ? std::string("none") : fmt::format("case {}", case_field->dump()));
  }
  if (field("checksum") != fnv1a_64_hex(body)) {
    throw core::InputError(
        name, fmt::format("checksum {}", field("checksum")),
        fmt::format("{} (the file is truncated or corrupted)", fnv1a_64_hex(body)));
  }
  try {
    const json document = json::parse(body);
    CheckpointContents contents{state_of_json(document), {}};
    if (const auto it = document.find(kBaselineField); it != document.end()) {
      if (!it->is_string() || it->get_ref<const std::string&>().empty()) {
        throw std::invalid_argument(fmt::format("\"{}\": expected a non-empty string, found {}",
                                                kBaselineField, it->dump().substr(0, 40)));
      }
      contents.baseline_state = it->get<std::string>();
    }
    return contents;
  } catch (const std::exception& e) {
    throw core::InputError(name, "a complete GA state", e.what());
  }
}

ga::GaState parse_checkpoint(std::string_view text, const std::string& name,
                             const CheckpointOwner& owner) {
  return parse_checkpoint_contents(text, name, owner).state;
}

CheckpointContents read_checkpoint_contents(const std::filesystem::path& path,
                                            const CheckpointOwner& owner) {
  return parse_checkpoint_contents(read_text_file(path.string(), "--resume", kMaxRunFileBytes),
                                   fmt::format("checkpoint {}", path.string()), owner);
}

ga::GaState read_checkpoint(const std::filesystem::path& path, const CheckpointOwner& owner) {
  return read_checkpoint_contents(path, owner).state;
}

}  // namespace vssga::app
