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
std::vector<double> doubles_of(const json& j) {
  if (!j.is_array())
    throw std::invalid_argument(fmt::format("expected an array, found {}", j.type_name()));
  std::vector<double> out;
  for (const json& v : j) out.push_back(double_of(v));
  return out;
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

/// `v` as a JSON string, escaped by nlohmann: a json string has no nested values, so it
/// allocates nothing to be destroyed (see below).
std::string json_quoted(std::string_view v) {
  return json(std::string(v)).dump();
}

// The state is written as text, not built as an nlohmann::json document: that document's
// destructor allocates (nlohmann/json#4653, #5135), so when memory runs out while a checkpoint
// is written the process would abort instead of reporting it (app/unwinding_memory.cpp). The
// text is the one nlohmann's dump() of the document wrote before (tests/app/test_checkpoint.cpp
// compares): compact, members in sorted order, doubles as the hex strings of bits_of.
class StateWriter {
 public:
  explicit StateWriter(std::string& out) : out_(out) {}

  /// `"key":` after a comma where a member or element came before.
  StateWriter& key(std::string_view name) {
    separate();
    out_ += '"';
    out_ += name;
    out_ += "\":";
    fresh_ = true;
    return *this;
  }
  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array() { open('['); }
  void end_array() { close(']'); }
  /// A value: inside an array, after a comma where an element came before.
  void bits(double v) { text('"' + bits_of(v) + '"'); }
  void boolean(bool v) { text(v ? "true" : "false"); }
  void integer(long long v) { text(fmt::format("{}", v)); }
  void count(std::size_t v) { text(fmt::format("{}", v)); }
  /// A value already written as JSON text.
  void raw(std::string_view json_text) { text(json_text); }
  /// A string that needs no escaping (the genome's '0' and '1').
  void plain_string(std::string_view v) {
    separate();
    out_ += '"';
    out_ += v;
    out_ += '"';
  }
  void doubles(std::span<const double> values) {
    begin_array();
    for (const double v : values) bits(v);
    end_array();
  }
  void result(const core::EvaluationResult& r) {
    begin_array();
    bits(r.cost);
    boolean(r.penalized);
    end_array();
  }
  void space(const ga::SearchSpace& space) {
    begin_object();
    key("bits").begin_array();
    for (const int b : space.bits()) integer(b);
    end_array();
    key("hi").begin_array();
    for (const ga::Interval& i : space.intervals()) bits(i.hi);
    end_array();
    key("lo").begin_array();
    for (const ga::Interval& i : space.intervals()) bits(i.lo);
    end_array();
    end_object();
  }

 private:
  void separate() {
    if (!fresh_) out_ += ',';
    fresh_ = false;
  }
  void text(std::string_view v) {
    separate();
    out_ += v;
  }
  void open(char c) {
    separate();
    out_ += c;
    fresh_ = true;
  }
  void close(char c) {
    out_ += c;
    fresh_ = false;
  }

  std::string& out_;
  bool fresh_ = true;  ///< nothing written yet in the innermost object or array (or after a key)
};

/// The state as one JSON object without its closing brace, so the cache can follow as the last
/// member. `baseline_state`, when not empty, is the "baseline" member.
void append_state_text(std::string& out, const ga::GaState& s, int cache_dimension,
                       std::string_view baseline_state) {
  StateWriter w(out);
  w.begin_object();
  if (!baseline_state.empty()) {
    w.key(kBaselineField).raw(json_quoted(baseline_state));
  }
  w.key("best").begin_object();
  w.key("generation").integer(s.best.generation);
  w.key("result").result(s.best.result);
  w.key("x").doubles(s.best.x);
  w.end_object();
  w.key("cache_dimension").integer(cache_dimension);
  w.key("cache_hits").count(s.cache_hits);
  w.key("evaluations").count(s.evaluations);
  w.key("history").begin_array();
  for (const ga::GenerationRecord& r : s.history) {
    w.begin_object();
    w.key("best_cost").bits(r.best_cost);
    w.key("best_x").doubles(r.best_x);
    w.key("cache_hits").count(r.cache_hits);
    w.key("evaluations").count(r.evaluations);
    w.key("generation").integer(r.generation);
    w.key("penalized").count(r.penalized);
    w.key("pop_best").bits(r.pop_best);
    w.key("pop_mean").bits(r.pop_mean);
    w.key("pop_median").bits(r.pop_median);
    w.key("pop_worst").bits(r.pop_worst);
    w.key("space").space(r.space);
    w.key("vss_state").integer(state_number(r.vss_state));
    w.key("wall_time_s").bits(r.wall_time_s);
    w.end_object();
  }
  w.end_array();
  w.key("next_generation").integer(s.next_generation);
  w.key("penalized").count(s.penalized);
  w.key("population").begin_array();
  for (const ga::Individual& ind : s.population) {
    w.begin_object();
    w.key("genome").plain_string(ind.genome.to_string());
    w.key("result").result(ind.result);
    w.key("x").doubles(ind.x);
    w.end_object();
  }
  w.end_array();
  w.key("space").space(s.space);
  w.key("stagnation").begin_object();
  w.key("narrowed_generations").integer(s.stagnation.narrowed_generations);
  w.key("reference_best_cost").bits(s.stagnation.reference_best_cost);
  w.key("stagnant_generations").integer(s.stagnation.stagnant_generations);
  w.key("state").integer(state_number(s.stagnation.state));
  w.end_object();
  w.key("transitions").begin_array();
  for (const ga::Transition& t : s.transitions) {
    w.begin_object();
    w.key("from").integer(state_number(t.from));
    w.key("generation").integer(t.generation);
    w.key("space_after").space(t.space_after);
    w.key("to").integer(state_number(t.to));
    w.end_object();
  }
  w.end_array();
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
  // By hand like the state (members in sorted order).
  return fmt::format(R"({{"case":{},"checksum":{},"config_hash":{},"format":{},"version":{}}})"
                     "\n",
                     owner.case_number, json_quoted(fnv1a_64_hex(state_json)),
                     json_quoted(owner.config_hash), json_quoted(kFormat),
                     json_quoted(VSSGA_VERSION_STRING));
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
  std::string state_json;
  append_state_text(state_json, state, dimension, baseline_state);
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
