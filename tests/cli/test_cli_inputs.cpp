// The catalogue of bad inputs: every entry runs the real vssga binary and checks the exit
// status and the exact error line (which field or argument, what was expected, what was
// found). Nothing a user can type may crash it, hang it or print a vague message.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "cli_driver.hpp"

namespace {

using namespace vssga;
using nlohmann::json;

/// One bad input. "{dir}" in args, files and message stands for the scratch directory. A
/// message ending in "..." is a prefix (the rest quotes a third-party parser verbatim).
struct BadInput {
  const char* what;
  std::vector<std::string> args;
  std::vector<std::pair<std::string, std::string>> files;
  int status;
  std::string message;
};

std::string substituted(std::string text, const std::string& dir) {
  for (std::size_t at = text.find("{dir}"); at != std::string::npos; at = text.find("{dir}", at)) {
    text.replace(at, 5, dir);
    at += dir.size();
  }
  return text;
}

/// The PUMA 560 robot file with `edit` applied.
std::string robot(const std::function<void(json&)>& edit) {
  json doc = json::parse(test::read_file(VSSGA_ROBOT_FILE));
  edit(doc);
  return doc.dump();
}

/// tune --print-config of a TOML text: validation without a run.
BadInput config(const char* what, const std::string& toml, std::string message) {
  return {what,
          {"tune", "--config", "{dir}/c.toml", "--print-config"},
          {{"c.toml", toml}},
          2,
          std::move(message)};
}

/// dynamics on a robot file.
BadInput robot_file(const char* what, const std::string& text, const std::string& message) {
  return {what,
          {"dynamics", "--robot", "{dir}/r.json", "--pose", "qz"},
          {{"r.json", text}},
          2,
          "--robot {dir}/r.json: " + message};
}

/// The sweep and report entries: bounds of --threads/--jobs, and results.csv rows that the
/// report refuses by line and column.
void append_sweep_and_report_inputs(std::vector<BadInput>& c) {
  const std::string sweep_file = "[base.ga]\npopulation = 8\ngenerations = 2\n[axes]\ncase = [1]\n";
  for (const char* seconds : {"-1", "90000"}) {
    c.push_back(
        {"a tune with a checkpoint interval outside 0..86400 s",
         {"tune", "--case", "1", "--out", "{dir}/out", "--checkpoint-interval", seconds},
         {},
         2,
         std::string("--checkpoint-interval: expected seconds in 0..86400, found ") + seconds});
  }
  for (const char* flag : {"--threads", "--jobs"}) {
    c.push_back({"a sweep with too many threads or jobs",
                 {"sweep", "--config", "{dir}/s.toml", "--out", "{dir}/out", flag, "100000"},
                 {{"s.toml", sweep_file}},
                 2,
                 std::string(flag) + ": expected an integer in 0..1024, found 100000"});
  }
  std::string header = "run_index,run_id,case,seed,vss,config_hash,best_ev,best_diverged";
  for (const char* kind : {"kv", "kp"}) {
    for (int i = 1; i <= 6; ++i) header += fmt::format(",{}{}", kind, i);
  }
  header +=
      ",last_improvement_generation,generations_to_1pct,generations,evaluations,cache_hits,"
      "diverged_evaluations,wall_time_s\n";
  const auto row = [](const char* vss, const char* best_ev, const char* diverged) {
    return fmt::format(
        "0,0000-case1,1,1,{},0123456789abcdef,{},{},1,1,1,1,1,1,1,1,1,1,1,1,2,2,2,"
        "16,0,0,0.5\n",
        vss, best_ev, diverged);
  };
  const auto report = [&](const char* what, const std::string& rows, const std::string& message) {
    c.push_back({what, {"report", "{dir}"}, {{"results.csv", header + rows}}, 2, message});
  };
  report("a report of a row with vss = maybe", row("maybe", "0.1", "0"),
         "{dir}/results.csv:2 column vss: expected true or false, found \"maybe\"");
  report("a report of a row with best_ev = nan", row("true", "nan", "0"),
         "{dir}/results.csv:2 column best_ev: expected a finite number, found nan");
  report("a report of a row with best_diverged = yes", row("true", "0.1", "yes"),
         "{dir}/results.csv:2 column best_diverged: expected 1 or 0, found \"yes\"");
  report("a report of a repeated run", row("true", "0.1", "0") + row("true", "0.1", "0"),
         "{dir}/results.csv:3 column run_index: expected one row per run, found \"0\" again (line "
         "2 too)");
  // The runs' own files: a history without the evaluations of each generation, and an arm
  // axis that the sweep lacks (named with the valid ones).
  const std::string history = "runs/0000-case1/case1/history.csv";
  c.push_back({"a report of a run whose history has no evaluations column",
               {"report", "{dir}"},
               {{"results.csv", header + row("true", "0.1", "0")},
                {history, "generation,best_ev\n0,0.1\n"}},
               2,
               "{dir}/" + history +
                   ":1 column evaluations: expected a column \"evaluations\" in the header, found "
                   "a header of 2 columns without it"});
  c.push_back(
      {"a report --arms algorithm of a sweep without that axis",
       {"report", "{dir}", "--arms", "algorithm"},
       {{"results.csv", header + row("true", "0.1", "0")},
        {history, "generation,best_ev,evaluations\n0,0.1,16\n"}},
       2,
       "--arms: expected an axis of the sweep other than seed and case: vss, found \"algorithm\""});
  {
    // An axis of the problem (here friction) changes what Ev measures: never an arm.
    std::string with_axis = header;
    with_axis.replace(with_axis.find(",config_hash"), 0, ",friction");
    std::string friction_row = row("true", "0.1", "0");
    friction_row.replace(friction_row.find(",0123456789abcdef"), 0, ",full");
    c.push_back({"a report --arms by an axis of the problem",
                 {"report", "{dir}", "--arms", "friction"},
                 {{"results.csv", with_axis + friction_row},
                  {history, "generation,best_ev,evaluations\n0,0.1,16\n"}},
                 2,
                 "--arms: expected an axis of the optimiser ([ga], [vss] or [gains] settings, vss "
                 "or arm): arms are compared on one problem, found \"friction\", a setting of the "
                 "problem (vssga report without --arms gives each of its values a group)"});
  }
  for (const char* axis : {"seed", "case"}) {
    c.push_back({"a report --arms by seed or case, axes that are never arms",
                 {"report", "{dir}", "--arms", axis},
                 {{"results.csv", header + row("true", "0.1", "0")},
                  {history, "generation,best_ev,evaluations\n0,0.1,16\n"}},
                 2,
                 fmt::format("--arms: expected an axis of the sweep other than seed and case: vss, "
                             "found \"{}\" (the {} of every arm)",
                             axis, std::string(axis) == "seed" ? "samples" : "groups")});
  }
  // --with: a directory that holds no sweep, and the report's own sweep again (each run once).
  const std::vector<std::pair<std::string, std::string>> one_run = {
      {"results.csv", header + row("true", "0.1", "0")},
      {history, "generation,best_ev,evaluations\n0,0.1,16\n"}};
  c.push_back({"a report --with a directory that holds no sweep",
               {"report", "{dir}", "--with", "{dir}/none"},
               one_run,
               2,
               "--with {dir}/none: DIR: expected a sweep directory with results.csv (vssga sweep "
               "--out DIR), found \"{dir}/none\""});
  c.push_back({"a report --with its own directory",
               {"report", "{dir}", "--with", "{dir}"},
               one_run,
               2,
               "{dir}/results.csv:2 column run_id: expected runs that no other merged sweep has, "
               "found \"0000-case1\", as at {dir}/results.csv:2"});
  // --with takes one directory, so DIR may follow it.
  c.push_back({"a report --with its own directory, given before it",
               {"report", "--with", "{dir}", "{dir}"},
               one_run,
               2,
               "{dir}/results.csv:2 column run_id: expected runs that no other merged sweep has, "
               "found \"0000-case1\", as at {dir}/results.csv:2"});
  // Round 3 (issue 25): every file the report reads is bounded before it is held, and a
  // history's generations are consecutive.
  const std::string id_row = row("true", "0.1", "0");
  const auto with_id = [&](const std::string& id) {
    std::string r = id_row;
    r.replace(r.find("0000-case1"), 10, id);
    return r;
  };
  report("a report of a run id longer than a file name", with_id(std::string(300, 'a')),
         "{dir}/results.csv:2 column run_id: expected a field of at most 255 bytes, found 300 "
         "bytes");
  report("a report of a run id of a megabyte", with_id(std::string(1 << 20, 'a')),
         "{dir}/results.csv:2: expected a line of at most 262144 bytes, found a longer line");
  report("a report of a run id with a character no run directory has", with_id("0000-case1;x"),
         "{dir}/results.csv:2 column run_id: expected a run directory name under runs/ (1 to 255 "
         "of A-Z a-z 0-9 . _ + -, not starting with '.'), found \"0000-case1;x\"");
  report("a report of a hidden run id", with_id(".0000-case1"),
         "{dir}/results.csv:2 column run_id: expected a run directory name under runs/ (1 to 255 "
         "of A-Z a-z 0-9 . _ + -, not starting with '.'), found \".0000-case1\"");
  c.push_back({"a report of a results.csv over 16 MiB",
               {"report", "{dir}"},
               {{"results.csv", header + std::string(17u << 20, '#')}},
               2,
               fmt::format("DIR: expected a file of at most 16777216 bytes, found "
                           "\"{{dir}}/results.csv\" ({} bytes)",
                           header.size() + (17u << 20))});
  report("a report of a results.csv of 300 columns", std::string(299, ',') + "\n",
         "{dir}/results.csv:2: expected " +
             std::to_string(std::count(header.begin(), header.end(), ',') + 1) +
             " fields, found 300");
  c.push_back({"a report of a header of 300 columns",
               {"report", "{dir}"},
               {{"results.csv", std::string(299, ',') + "\n"}},
               2,
               "{dir}/results.csv:1: expected at most 256 columns, found 300"});
  for (const auto& [generations, line, found] :
       {std::tuple<std::string, int, std::string>{"0,0.1,16\n0,0.1,16\n", 3, "0"},
        {"0,0.1,16\n2,0.1,16\n", 3, "2"},
        {"1,0.1,16\n", 2, "1"}}) {
    c.push_back({"a report of a history whose generations are not consecutive from 0",
                 {"report", "{dir}"},
                 {{"results.csv", header + id_row},
                  {history, "generation,best_ev,evaluations\n" + generations}},
                 2,
                 fmt::format("{{dir}}/{}:{} column generation: expected generation {} (one row per "
                             "generation, from 0), found \"{}\"",
                             history, line, line - 2, found)});
  }
  c.push_back({"a report of a transitions file with a line of 5000 bytes",
               {"report", "{dir}"},
               {{"results.csv", header + id_row},
                {history, "generation,best_ev,evaluations\n0,0.1,16\n"},
                {"runs/0000-case1/case1/transitions.csv",
                 "generation,from,to\n" + std::string(5000, '1') + "\n"}},
               2,
               "{dir}/runs/0000-case1/case1/transitions.csv:2: expected a line of at most 4096 "
               "bytes, found a longer line"});
  c.push_back({"a report of a sweep named with 300 bytes",
               {"report", "{dir}"},
               {{"results.csv", header + id_row},
                {history, "generation,best_ev,evaluations\n0,0.1,16\n"},
                {"sweep.toml", "[sweep]\nname = \"" + std::string(300, 'n') + "\"\n"}},
               2,
               "{dir}/sweep.toml: sweep.name: expected a name of at most 255 bytes, found 300 "
               "bytes"});
  c.push_back({"a sweep named with 300 bytes",
               {"sweep", "--config", "{dir}/s.toml", "--print-plan"},
               {{"s.toml", "[sweep]\nname = \"" + std::string(300, 'n') + "\"\n" + sweep_file}},
               2,
               "sweep.name: expected a name of at most 255 bytes, found 300 bytes"});
  // Issue 23: one box for every arm, the report's targets, arm labels, --mixed-boxes alone.
  c.push_back({"a sweep box without kv",
               {"sweep", "--config", "{dir}/s.toml", "--print-plan"},
               {{"s.toml", "[sweep]\nbox = { kp = [1e3, 1e6] }\n" + sweep_file}},
               2,
               "sweep.box.kv: expected [min, max], found none"});
  c.push_back({"a sweep box with max below min",
               {"sweep", "--config", "{dir}/s.toml", "--print-plan"},
               {{"s.toml", "[sweep]\nbox = { kp = [1e3, 1e6], kv = [500, 50] }\n" + sweep_file}},
               2,
               "sweep.box.kv: expected [min, max] with 0 < min < max, both finite, found [500, "
               "50]"});
  c.push_back({"a sweep box that Table 1's start of the recentred VSS-GA does not fit",
               {"sweep", "--config", "{dir}/s.toml", "--print-plan"},
               {{"s.toml", "[sweep]\nbox = { kp = [1e3, 1e4], kv = [50, 5000] }\n" + sweep_file}},
               2,
               "sweep.box (run 0000-case1): expected a box holding the space the recentred VSS-GA "
               "starts from, [gains] Kp [1000, 35000] x Kv [50, 220], found Kp [1000, 10000] x Kv "
               "[50, 5000]"});
  c.push_back({"sweep targets with a negative Ev",
               {"sweep", "--config", "{dir}/s.toml", "--print-plan"},
               {{"s.toml", "[sweep]\ntargets = [0.2, -0.1]\n" + sweep_file}},
               2,
               "sweep.targets[1]: expected a finite number > 0, found -0.1"});
  c.push_back({"a report of a sweep whose targets are not numbers",
               {"report", "{dir}"},
               {{"results.csv", header + id_row},
                {history, "generation,best_ev,evaluations\n0,0.1,16\n"},
                {"sweep.toml", "[sweep]\ntargets = [\"low\"]\n"}},
               2,
               "{dir}/sweep.toml: sweep.targets[0]: expected a finite number > 0, found a string"});
  c.push_back({"an explicit run without an arm when the first has one",
               {"sweep", "--config", "{dir}/s.toml", "--print-plan"},
               {{"s.toml", "[[runs]]\narm = \"a\"\n[[runs]]\nseed = 2\n"}},
               2,
               "runs[1].arm: expected an arm, as runs[0] has one, found none"});
  c.push_back({"report --mixed-boxes without --arms",
               {"report", "{dir}", "--mixed-boxes"},
               one_run,
               2,
               "--mixed-boxes: expected --arms AXIS with it, found --mixed-boxes alone"});
  c.push_back({"an empty report --with",
               {"report", "{dir}", "--with", ""},
               one_run,
               2,
               "--with: expected a value, found an empty string"});
}

/// Round 3 (issue 25): every number typed on the command line goes through one parser, decimal
/// only, and a refusal quotes what was typed (never "inf", a clamped value or CLI11's "Could
/// not convert"); options that a command would ignore are refused.
void append_number_inputs(std::vector<BadInput>& c) {
  const std::string sweep_file = "[base.ga]\npopulation = 8\ngenerations = 2\n[axes]\ncase = [1]\n";
  for (const char* seconds : {"1e400", "2s", "0x10", "0x1p3", "inf"}) {
    c.push_back(
        {"a checkpoint interval that is no decimal number of seconds in range",
         {"tune", "--case", "1", "--out", "{dir}/out", "--checkpoint-interval", seconds},
         {},
         2,
         std::string("--checkpoint-interval: expected seconds in 0..86400, found ") + seconds});
  }
  for (const char* period : {"1e400", "0x1p-10"}) {
    c.push_back({"a servo period that is no finite decimal number",
                 {"simulate", "--case", "1", "--servo-period", period},
                 {},
                 2,
                 std::string("--servo-period: expected a finite number, found ") + period +
                     (std::string(period) == "1e400" ? " (out of the range of a double)" : "")});
  }
  for (const char* flag : {"--threads", "--jobs"}) {
    for (const char* count : {"99999999999999999999", "1e3", "0x10"}) {
      c.push_back({"a sweep thread or job count beyond 64 bits, or not a decimal integer",
                   {"sweep", "--config", "{dir}/s.toml", "--out", "{dir}/out", flag, count},
                   {{"s.toml", sweep_file}},
                   2,
                   std::string(flag) + ": expected an integer in 0..1024, found " + count});
    }
  }
  c.push_back(
      {"--lockstep under MPI, where each rank runs one run at a time",
       {"sweep", "--config", "{dir}/s.toml", "--out", "{dir}/out", "--lockstep", "--mpi", "on"},
       {{"s.toml", sweep_file}},
       2,
       "--lockstep: expected a sweep in one process (without MPI), found a sweep under MPI, one "
       "run at a time per rank"});
  c.push_back({"a case beyond 64 bits",
               {"simulate", "--case", "99999999999999999999"},
               {},
               2,
               "--case: expected an integer in 1..4, found 99999999999999999999"});
  c.push_back({"substeps beyond an int (an option without a range of its own)",
               {"simulate", "--case", "1", "--substeps", "4294967297"},
               {},
               2,
               "--substeps: expected an integer in -2147483648..2147483647, found 4294967297"});
  c.push_back({"a hexadecimal seed",
               {"tune", "--seed", "0x10", "--print-config"},
               {},
               2,
               "--seed: expected an integer in 0..9223372036854775807, found 0x10"});
  c.push_back({"a thread count in exponent form for verify",
               {"verify", "--threads", "1e3"},
               {},
               2,
               "--threads: expected an integer in 0..1024, found 1e3"});
  c.push_back({"a generation count with a decimal point",
               {"tune", "--generations", "2.0", "--print-config"},
               {},
               2,
               "--generations: expected an integer in 1..10000000, found 2.0"});
  for (const char* option : {"--config", "--out"}) {
    c.push_back({"a sweep option before merge, which would be ignored",
                 {"sweep", option, "{dir}/x", "merge", "{dir}/a", "{dir}/b"},
                 {},
                 2,
                 std::string(option) +
                     ": expected no option of vssga sweep before merge but --quiet and --force "
                     "(vssga sweep merge OUT DIR...), found " +
                     option + " before merge"});
  }
}

std::vector<BadInput> catalogue() {
  const std::string one_case = "[run]\ncases = [1]\n";
  std::vector<BadInput> c = {
      // --- malformed TOML, unknown names, wrong types
      config("malformed TOML", "[ga\n", "{dir}/c.toml:1:4: expected valid TOML, found ..."),
      config("a key without a value", "[ga]\npopulation =\n",
             "{dir}/c.toml:2:13: expected valid TOML, found ..."),
      config("not UTF-8", "\xff\xfe[ga]\n", "{dir}/c.toml:1:1: expected valid TOML, found ..."),
      config("nesting 100000 deep",
             "[ga]\npopulation = " + std::string(100000, '[') + std::string(100000, ']'),
             "{dir}/c.toml:2:270: expected valid TOML, found Error while parsing value: exceeded "
             "maximum nested value depth of 256 (TOML_MAX_NESTED_VALUES)"),
      config(
          "an unknown key", "[ga]\npopulaton = 10\n",
          "ga.populaton: expected a known key (did you mean ga.population?), found an unknown key"),
      config("an unknown section", "[simulaton]\n",
             "simulaton: expected a known section (did you mean [simulation]?), found an unknown "
             "section"),
      config("a key that is a table", "ga = 5\n", "ga: expected a table, found an integer"),
      config("a control character in a key", "[\"ga\\u0000x\"]\n",
             "ga\\x00x: expected a known section (did you mean [ga]?), found an unknown section"),
      config("a string for an integer", "[ga]\npopulation = \"many\"\n",
             "ga.population: expected an integer, found a string"),
      config("a float for an integer", "[ga]\npopulation = 10.5\n",
             "ga.population: expected an integer, found a float"),
      config("an integer for a boolean", "[vss]\nenabled = 1\n",
             "vss.enabled: expected true or false, found an integer"),
      config("a string for a number", "[simulation]\nservo_period_s = \"1ms\"\n",
             "simulation.servo_period_s: expected a number, found a string"),
      config("a scalar for the case list", "[run]\ncases = 1\n",
             "run.cases: expected an array of case numbers, found an integer"),
      config("a date for a number", "[ga]\nmutation_probability = 1979-05-27\n",
             "ga.mutation_probability: expected a number, found a date/time"),
      config("a newline in a string value", "[simulation]\nintegrator = \"rk4\\nX\"\n",
             "simulation.integrator: expected rk4 or euler, found \"rk4\\nX\""),
      config("a 100 kB string value",
             "[simulation]\nintegrator = \"" + std::string(100000, 'x') + "\"\n",
             "simulation.integrator: expected rk4 or euler, found \"" + std::string(299, 'x') +
                 "... (99702 more bytes)"),
      config("an unknown integrator", "[simulation]\nintegrator = \"rk5\"\n",
             "simulation.integrator: expected rk4 or euler, found \"rk5\""),
      config("an unknown friction mode", "[simulation]\nfriction = \"sticky\"\n",
             "simulation.friction: expected full, viscous or none, found \"sticky\""),
      config("a lane width that does not exist", "[simulation]\nlanes = 3\n",
             "simulation.lanes: expected 0 (automatic), 1 (scalar), 2, 4 or 8, found 3"),
      // The servo loop (docs/METHOD.md section 4.1).
      config("an unknown plant", "[simulation]\nplant = \"kuka\"\n",
             "simulation.plant: expected ideal or puma, found \"kuka\""),
      config("negative encoder counts",
             "[simulation]\ncounts_per_rad = [1e4, 1e4, -1, 1e4, 1e4, 1e4]\n",
             "simulation.counts_per_rad[3]: expected a finite resolution >= 0 counts/rad (0: "
             "exact angles), found -1"),
      config("five encoder resolutions", "[simulation]\ncounts_per_rad = [1, 2, 3, 4, 5]\n",
             "simulation.counts_per_rad: expected one number, or an array of 6 (joints 1-6), "
             "found 5 items"),
      config("a NaN noise sigma", "[simulation]\nnoise_sigma_rad = nan\n",
             "simulation.noise_sigma_rad[1]: expected a finite standard deviation >= 0 rad (0: "
             "no noise), found nan"),
      config("a negative noise seed", "[simulation]\nnoise_seed = -1\n",
             "simulation.noise_seed: expected a seed >= 0, found -1"),
      config("a delay as long as the run",
             "[simulation]\ndelay_periods = 60\n[trajectory]\ntotal_time_s = 0.06\n"
             "ramp_time_s = 0.01\n",
             "simulation.delay_periods: expected an integer in 0..59 (at most 64, and shorter than "
             "the run's 60 servo steps), found 60"),
      config("a delay beyond the longest", "[simulation]\ndelay_periods = 100000\n",
             "simulation.delay_periods: expected an integer in 0..64, found 100000"),
      config("a cutoff above the Nyquist frequency",
             "[simulation]\nvelocity_estimate = \"filtered\"\nvelocity_cutoff_hz = 600\n",
             "simulation.velocity_cutoff_hz: expected a cutoff in (0, 500) Hz, below the Nyquist "
             "frequency of the servo period, found 600"),
      config("a filter without a cutoff", "[simulation]\nvelocity_estimate = \"filtered\"\n",
             "simulation.velocity_cutoff_hz: expected a cutoff in (0, 500) Hz, below the Nyquist "
             "frequency of the servo period, found 0"),
      config("an unknown velocity estimate", "[simulation]\nvelocity_estimate = \"kalman\"\n",
             "simulation.velocity_estimate: expected exact, difference or filtered, found "
             "\"kalman\""),
      config("a torque limit of 0",
             "[simulation]\ntorque_limit_nm = [97.6, 186.4, 89.4, 0, 20, 21]\n",
             "simulation.torque_limit_nm[4]: expected a finite limit > 0 N m, found 0"),
      {"an unknown --plant",
       {"simulate", "--case", "1", "--plant", "Puma"},
       {},
       2,
       "--plant: expected ideal or puma, found \"Puma\""},
      {"a --trace-period that is not a multiple of the servo period",
       {"simulate", "--case", "1", "--trace-period", "0.0015", "--out", "{dir}/o"},
       {},
       2,
       "--trace-period: expected a whole multiple of the servo period 0.001 s (that period: every "
       "servo step), found 0.0015"},
      {"a scan axis of unknown name",
       {"scan", "--case", "1", "--x", "kq_scale:0.1:10:5", "--out", "{dir}/s"},
       {},
       2,
       "--x: expected NAME:LOW:HIGH:POINTS[:log|:lin] with NAME kp_scale, kv_scale, kp1..kp6 or "
       "kv1..kv6, found \"kq_scale:0.1:10:5\""},
      {"a scan axis with one point",
       {"scan", "--case", "1", "--y", "kv2:50:100:1", "--out", "{dir}/s"},
       {},
       2,
       "--y: expected NAME:LOW:HIGH:POINTS[:log|:lin] with NAME kp_scale, kv_scale, kp1..kp6 or "
       "kv1..kv6 with POINTS an integer in 2..1000, found \"kv2:50:100:1\""},
      {"the same scan axis twice",
       {"scan", "--case", "1", "--x", "kp3:1e3:1e4:3", "--y", "kp3:1e3:1e5:3", "--out", "{dir}/s"},
       {},
       2,
       "--y: expected an axis other than --x (kp3), found kp3"},
      // --- scenarios (issue 24): one line naming the scenario's index and key
      config("an empty scenario list", "scenarios = []\n",
             "scenarios: expected at least one [[scenarios]] table, found an empty list"),
      config("a scenario list of numbers", "scenarios = [1, 2]\n",
             "scenarios: expected at least one [[scenarios]] table, found an array of non-tables"),
      config("an unknown scenario key", "[[scenarios]]\ncase = 1\n[[scenarios]]\npayload = 2\n",
             "scenarios[1].payload: expected a scenario key (did you mean payload_kg?), found an "
             "unknown key"),
      config("a GA setting in a scenario", "[[scenarios]]\npopulation = 10\n",
             "scenarios[0].population: expected a scenario key (did you mean friction?), found an "
             "unknown key"),
      config(
          "a string for a scenario's payload",
          "[[scenarios]]\ncase = 1\n[[scenarios]]\ncase = 2\n[[scenarios]]\npayload_kg = \"2\"\n",
          "scenarios[2].payload_kg: expected a number, found a string"),
      config("a negative scenario payload",
             "[[scenarios]]\ncase = 1\n[[scenarios]]\ncase = 2\n[[scenarios]]\npayload_kg = -3\n",
             "scenarios[2].payload_kg: expected a finite mass >= 0 kg, found -3"),
      config("a scenario of case 5", "[[scenarios]]\ncase = 5\n",
             "scenarios[0].case: expected case 1, 2, 3 or 4, found 5"),
      config("scenario weights summing to 0",
             "[[scenarios]]\ncase = 1\nweight = 0\n[[scenarios]]\ncase = 2\nweight = 0\n",
             "scenarios.weight: expected weights summing to a number > 0, found 0"),
      config("a negative scenario weight", "[[scenarios]]\ncase = 1\nweight = -1\n",
             "scenarios[0].weight: expected a finite weight >= 0, found -1"),
      config("a weight under the max",
             "[run]\nobjective = \"max\"\n[[scenarios]]\ncase = 1\nweight = 2\n",
             "scenarios[0].weight: expected a weight only under run.objective = \"mean\", found "
             "weight 2 under \"max\""),
      config("a quantile above 1",
             "[run]\nobjective = \"quantile\"\nquantile = 1.5\n[[scenarios]]\ncase = 1\n",
             "run.quantile: expected a level in (0, 1], found 1.5"),
      config("a quantile of 0",
             "[run]\nobjective = \"quantile\"\nquantile = 0\n[[scenarios]]\ncase = 1\n",
             "run.quantile: expected a level in (0, 1], found 0"),
      config("an unknown objective", "[run]\nobjective = \"median\"\n[[scenarios]]\ncase = 1\n",
             "run.objective: expected mean, max or quantile, found \"median\""),
      config("an objective without scenarios", "[run]\nobjective = \"max\"\n",
             "run.objective: expected \"mean\" without [[scenarios]] (nothing to aggregate), found "
             "\"max\""),
      config("run.cases beside scenarios", "[run]\ncases = [1, 2]\n[[scenarios]]\ncase = 1\n",
             "run.cases: expected no run.cases with [[scenarios]] (each scenario names its case), "
             "found run.cases = [ 1, 2 ] and 1 scenarios"),
      config("validation without scenarios", "[[validation]]\ncase = 1\n",
             "validation: expected [[validation]] only with [[scenarios]] (a run over scenarios), "
             "found 1 validation scenarios and no [[scenarios]]"),
      config("a bad validation scenario",
             "[[scenarios]]\ncase = 1\n[[validation]]\ncase = 1\nmass_scale = 0\n",
             "validation[0].mass_scale: expected ..."),
      config("a scenario listed twice",
             "[[scenarios]]\ncase = 1\n[[scenarios]]\ncase = 2\n[[scenarios]]\ncase = 1\n",
             "scenarios[2]: expected a scenario whose settings differ from every other's (to "
             "count one twice: weight = 2), found the settings of scenarios[0]"),
      config("a validation scenario that is a tuning scenario",
             "[[scenarios]]\ncase = 1\n[[scenarios]]\ncase = 2\n[[validation]]\ncase = 2\n",
             "validation[0]: expected a scenario whose settings differ from every other's (to "
             "count one twice: weight = 2), found the settings of scenarios[1]"),
      config("two scenarios of one name",
             "[[scenarios]]\nname = \"a\"\ncase = 1\n[[validation]]\nname = \"a\"\ncase = 2\n",
             "validation[0]: expected a label unlike every other scenario's (set name), found "
             "\"a\", the label of scenarios[0]"),
      {"--case beside scenarios",
       {"tune", "--config", "{dir}/c.toml", "--case", "2", "--print-config"},
       {{"c.toml", "[[scenarios]]\ncase = 1\n"}},
       2,
       "run.cases: expected no run.cases with [[scenarios]] (each scenario names its case), found "
       "run.cases = [2] and 1 scenarios"},
      {"a cross-eval gain file with five gains",
       {"cross-eval", "--gains", "{dir}/g.toml", "--config", "{dir}/c.toml", "--out", "{dir}/o"},
       {{"g.toml", "[[gains]]\nkp = [1, 2, 3, 4, 5]\nkv = 200\n"},
        {"c.toml", "[[scenarios]]\ncase = 1\n"}},
       2,
       "{dir}/g.toml: gains[0].kp: expected one number, or an array of 6 (axes 1-6), found 5 "
       "items"},
      {"a cross-eval gain set named by a number",
       {"cross-eval", "--gains", "{dir}/g.toml", "--config", "{dir}/c.toml", "--out", "{dir}/o"},
       {{"g.toml", "[[gains]]\nname = 5\nkp = 1000\nkv = 200\n"},
        {"c.toml", "[run]\ncases = [1]\n"}},
       2,
       "{dir}/g.toml: gains[0].name: expected a non-empty string (the row's name in matrix.csv), "
       "found an integer"},
      {"two cross-eval gain sets of one name",
       {"cross-eval", "--gains", "{dir}/g.toml", "{dir}/h.toml", "--config", "{dir}/c.toml",
        "--out", "{dir}/o"},
       {{"g.toml", "[[gains]]\nname = \"a\"\nkp = 1000\nkv = 200\n"},
        {"h.toml",
         "[[gains]]\nname = \"b\"\nkp = 1000\nkv = 200\n"
         "[[gains]]\nname = \"a\"\nkp = 2000\nkv = 100\n"},
        {"c.toml", "[run]\ncases = [1]\n"}},
       2,
       "--gains: expected gain sets of distinct names (the rows of matrix.csv), found \"a\" twice, "
       "from {dir}/g.toml and {dir}/h.toml"},
      {"a cross-eval gain of 0",
       {"cross-eval", "--gains", "{dir}/g.toml", "--config", "{dir}/c.toml", "--out", "{dir}/o"},
       {{"g.toml", "[[gains]]\nkp = 0\nkv = 200\n"}, {"c.toml", "[run]\ncases = [1]\n"}},
       2,
       "{dir}/g.toml: gains[0].kp: expected finite gains > 0, found 0"},
      {"a --lanes width that does not exist",
       {"tune", "--lanes", "3", "--out", "{dir}/out"},
       {},
       2,
       "--lanes: expected 0 (automatic), 1 (scalar), 2, 4 or 8, found 3"},
      // --- cases
      config("case 5", "[run]\ncases = [5]\n",
             "run.cases: expected case numbers 1, 2, 3 or 4, found 5"),
      config("a case that wraps to 1 as an int", "[run]\ncases = [4294967297]\n",
             "run.cases: expected case numbers 1, 2, 3 or 4, found 4294967297"),
      config("no case", "[run]\ncases = []\n",
             "run.cases: expected at least one case, found an empty list"),
      config("a repeated case", "[run]\ncases = [1, 1]\n",
             "run.cases: expected distinct case numbers, found case 1 twice"),
      config("a negative seed", "[run]\nseed = -1\n", "run.seed: expected a seed >= 0, found -1"),
      // --- out-of-range values
      config("a negative gain bound", "[gains]\nkv_min = -5\n",
             "gains.kv_min: expected a finite gain > 0, found -5"),
      config("a negative manual gain", "[gains]\nmanual_kp = -1\n",
             "gains.manual_kp: expected a gain in [kp_min, kp_max] = [1000, 35000], found -1"),
      config("a manual gain outside the space", "[gains]\nmanual_kv = 300\n",
             "gains.manual_kv: expected a gain in [kv_min, kv_max] = [50, 220], found 300"),
      config("an empty search interval", "[gains]\nkp_min = 5000\nkp_max = 5000\n",
             "gains.kp_max: expected a finite gain > kp_min = 5000, found 5000"),
      config("a reversed search interval", "[gains]\nkv_min = 200\nkv_max = 100\nmanual_kv = 150\n",
             "gains.kv_max: expected a finite gain > kv_min = 200, found 100"),
      config("a negative initial half-width", "[gains]\ninitial_kp_half_width = -1\n",
             "gains.initial_kp_half_width: expected a finite half-width >= 0, found -1"),
      config("a zero narrowing half-width", "[vss]\nkv_half_width = 0\n",
             "vss.kv_half_width: expected a finite half-width > 0, found 0"),
      config("0 bits", "[gains]\nkp_bits = 0\n",
             "gains.kp_bits: expected an integer in 1..32, found 0"),
      config("33 bits", "[gains]\nkv_bits = 33\n",
             "gains.kv_bits: expected an integer in 1..32, found 33"),
      config("65 bits", "[gains]\nkv_bits = 65\n",
             "gains.kv_bits: expected an integer in 1..32, found 65"),
      config("more elites than individuals", "[ga]\npopulation = 10\nelites = 12\n",
             "ga.elites: expected 0 <= elites < population - 1 = 9, found 12"),
      config("as many elites as individuals less one", "[ga]\npopulation = 7\n",
             "ga.elites: expected 0 <= elites < population - 1 = 6, found 6"),
      config("negative elites", "[ga]\nelites = -1\n",
             "ga.elites: expected 0 <= elites < population - 1 = 99, found -1"),
      config("a tournament larger than the population",
             "[ga]\npopulation = 10\nelites = 2\ntournament_size = 11\n",
             "ga.tournament_size: expected 1..population = 1..10, found 11"),
      config("a probability above 1", "[ga]\ncrossover_probability = 1.5\n",
             "ga.crossover_probability: expected a probability in [0, 1], found 1.5"),
      config("a negative probability", "[ga]\nmutation_probability = -0.1\n",
             "ga.mutation_probability: expected a probability in [0, 1], found -0.1"),
      config("a zero servo period", "[simulation]\nservo_period_s = 0\n",
             "simulation.servo_period_s: expected a finite period > 0 s, found 0"),
      config("a negative servo period", "[simulation]\nservo_period_s = -0.001\n",
             "simulation.servo_period_s: expected a finite period > 0 s, found -0.001"),
      config("a sample period that is no multiple of the servo period",
             "[simulation]\nservo_period_s = 0.003\n",
             "simulation.servo_period_s: expected a period that divides the sample period 0.01 s, "
             "found 0.003"),
      config("a servo period longer than the sample period",
             "[simulation]\nservo_period_s = 0.02\n",
             "simulation.servo_period_s: expected a period that divides the sample period 0.01 s, "
             "found 0.02"),
      config("a zero sample period", "[trajectory]\nsample_period_s = 0\n",
             "trajectory.sample_period_s: expected a period in (0, total_time_s = 5] s, found 0"),
      config("a negative total time", "[trajectory]\ntotal_time_s = -1\n",
             "trajectory.total_time_s: expected a finite time > 0 s, found -1"),
      config(
          "a ramp longer than half the motion", "[trajectory]\nramp_time_s = 3\n",
          "trajectory.ramp_time_s: expected a time in (0, total_time_s / 2] = (0, 2.5] s, found 3"),
      config("zero substeps", "[simulation]\nsubsteps = 0\n",
             "simulation.substeps: expected an integer in 1..1000, found 0"),
      config("a negative payload", "[model_error]\npayload_kg = -2\n",
             "model_error.payload_kg: expected a finite mass >= 0 kg, found -2"),
      config("a zero mass scale", "[model_error]\nmass_scale = 0\n",
             "model_error.mass_scale: expected a finite factor > 0, found 0"),
      config("a tolerance of 1", "[vss]\nrelative_tolerance = 1\n",
             "vss.relative_tolerance: expected a value in [0, 1), found 1"),
      config("a zero penalty", "[simulation]\npenalty = 0\n",
             "simulation.penalty: expected a finite penalty > 0, found 0"),
      config("an unknown arm configuration", "[simulation]\ninitial_configuration = \"lefty\"\n",
             "simulation.initial_configuration: expected ..."),
      // --- NaN and infinity
      config("a NaN period", "[simulation]\nservo_period_s = nan\n",
             "simulation.servo_period_s: expected a finite period > 0 s, found nan"),
      config("a NaN probability", "[ga]\nswap_probability = nan\n",
             "ga.swap_probability: expected a probability in [0, 1], found nan"),
      config("an infinite gain bound", "[gains]\nkp_max = inf\n",
             "gains.kp_max: expected a finite gain > kp_min = 1000, found inf"),
      config("a NaN manual gain", "[gains]\nmanual_kv = nan\n",
             "gains.manual_kv: expected a gain in [kv_min, kv_max] = [50, 220], found nan"),
      config("an infinite penalty", "[simulation]\npenalty = inf\n",
             "simulation.penalty: expected a finite penalty > 0, found inf"),
      config("a NaN amplitude", "[trajectory]\namplitude_m = nan\n",
             "trajectory.amplitude_m: expected a finite amplitude >= 0 m, found nan"),
      config("an infinite mass scale", "[model_error]\nmass_scale = inf\n",
             "model_error.mass_scale: expected a finite factor > 0, found inf"),
      config("a -inf divergence bound", "[simulation]\ndivergence_bound_m = -inf\n",
             "simulation.divergence_bound_m: expected a finite bound > 0 m, found -inf"),
      config("a NaN tolerance", "[vss]\nrelative_tolerance = nan\n",
             "vss.relative_tolerance: expected a value in [0, 1), found nan"),
      config("a NaN half-width", "[vss]\nkp_half_width = nan\n",
             "vss.kp_half_width: expected a finite half-width > 0, found nan"),
      config("a NaN start point", "[trajectory]\nstart_m = [nan, 0, 0]\n",
             "trajectory.start_m: expected finite numbers, found a non-finite value"),
      // --- huge values: refused with the bound, never an out-of-memory or a hang
      config("population 10^9", "[ga]\npopulation = 1000000000\n",
             "ga.population: expected an integer in 2..1000000, found 1000000000"),
      config("10^9 generations", "[ga]\ngenerations = 1000000000\n",
             "ga.generations: expected an integer in 1..10000000, found 1000000000"),
      config("a run too large for memory", "[ga]\npopulation = 100000\ngenerations = 100\n",
             "ga.population * (ga.generations + 1): expected at most 1000000 evaluations per case "
             "(memory: up to 1.5 KiB each), found 100000 * 101 = 10100000"),
      config("10^7 generations of 2", "[ga]\npopulation = 2\nelites = 0\ngenerations = 10000000\n",
             "ga.population * (ga.generations + 1): expected at most 1000000 evaluations per case "
             "(memory: up to 1.5 KiB each), found 2 * 10000001 = 20000002"),
      config("the largest integer", "[ga]\npopulation = 9223372036854775807\n",
             "ga.population: expected an integer in 2..1000000, found 9223372036854775807"),
      config("an integer beyond 64 bits", "[ga]\npopulation = 9223372036854775808\n",
             "{dir}/c.toml:2:33: expected valid TOML, found Error while parsing decimal integer: "
             "'9223372036854775808' is not representable in 64 bits"),
      config("a window that wraps as an int", "[vss]\nwindow_generations = 4294967297\n",
             "vss.window_generations: expected an integer in 1..10000000, found 4294967297"),
      config("a million substeps", "[simulation]\nsubsteps = 1000000\n",
             "simulation.substeps: expected an integer in 1..1000, found 1000000"),
      config("a motion of 10^9 s", "[trajectory]\ntotal_time_s = 1e9\n",
             "trajectory.sample_period_s: expected at most 100000 samples (total_time_s / "
             "sample_period_s), found 0.01 (1e+11 samples)"),
      config("a servo period of 1e-12 s", "[simulation]\nservo_period_s = 1e-12\n",
             "simulation.servo_period_s: expected at most 10000000 integrator steps per run "
             "(total_time_s / servo_period_s * substeps), found 1e-12 (5e+12 steps)"),
      // --- paths the arm cannot follow
      config(
          "an unreachable start pose", one_case + "[trajectory]\nstart_m = [5, 0, 0]\n",
          "trajectory: expected a start pose the arm can reach, found t = 0 s, position "
          "(5.0000, 0.0000, 0.0000) m unreachable (pose: expected a wrist centre within reach ..."),
      config("a path that leaves the workspace",
             one_case + "[trajectory]\nend_m = [1.5, -0.15, 0]\n",
             "trajectory: expected a path inside the workspace, found t = ..."),
      config("a path through a singularity", one_case + "[trajectory]\nend_m = [0.8, -0.15, 0.3]\n",
             "trajectory: expected a path that keeps one arm configuration, found t = 3.770 s, "
             "position (0.7051, -0.1500, 0.3162) m: the solution jumps by 3.115 rad (a singularity "
             "is crossed)"),
      config("a bad path in one of several cases",
             "[run]\ncases = [1, 3]\n[trajectory]\nstart_m = [5, 0, 0]\n",
             "case 1: trajectory: expected a start pose the arm can reach, found t = 0 s, position "
             "..."),
      // --- configuration files that are not files
      {"a missing configuration file",
       {"tune", "--config", "{dir}/missing.toml"},
       {},
       2,
       "--config: expected a readable file, found \"{dir}/missing.toml\" (No such file or "
       "directory)"},
      {"a directory as configuration",
       {"tune", "--config", "{dir}"},
       {},
       2,
       "--config: expected a regular file, found \"{dir}\" (a directory)"},
      {"an endless configuration file",
       {"tune", "--config", "/dev/zero"},
       {},
       2,
       "--config: expected a regular file, found \"/dev/zero\" (a character device)"},
      // --- robot files
      robot_file("truncated JSON", robot([](json&) {}).substr(0, 300),
                 "robot file: expected valid JSON, found [json.exception.parse_error.101] parse "
                 "error at ..."),
      robot_file("an empty robot file", "", "robot file: expected valid JSON, found ..."),
      robot_file("a JSON array", "[1, 2]",
                 "robot file: expected a JSON object, found an array of 2 items"),
      robot_file("5 links", robot([](json& d) { d["links"].erase(5); }),
                 "links: expected an array of exactly 6 links, found 5 links"),
      robot_file("7 links", robot([](json& d) { d["links"].push_back(d["links"][5]); }),
                 "links: expected an array of exactly 6 links, found 7 links"),
      robot_file("no links", robot([](json& d) { d.erase("links"); }),
                 "links: expected a value, found nothing (the field is missing)"),
      robot_file("a non-PSD inertia", robot([](json& d) {
                   d["links"][2]["I"] = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}};
                 }),
                 "links[2].I (joint 3): expected a positive semi-definite inertia tensor, found "
                 "smallest eigenvalue -1"),
      robot_file(
          "an asymmetric inertia", robot([](json& d) { d["links"][1]["I"][0][1] = 0.5; }),
          "links[1].I (joint 2): expected a symmetric 3x3 inertia tensor, found I[0][1]=0.5, "
          "I[1][0]=0, I[0][2]=0, I[2][0]=0, I[1][2]=0, I[2][1]=0"),
      robot_file("a 2x3 inertia", robot([](json& d) {
                   d["links"][1]["I"] = {{1, 0, 0}, {0, 1, 0}};
                 }),
                 "links[1].I: expected a 3x3 array of rows, found 2 rows"),
      robot_file("a string for a mass", robot([](json& d) { d["links"][0]["m"] = "heavy"; }),
                 "links[0].m: expected a number, found a string (\"heavy\")"),
      robot_file("a missing gear ratio", robot([](json& d) { d["links"][3].erase("G"); }),
                 "links[3].G: expected a value, found nothing (the field is missing)"),
      robot_file("a negative mass", robot([](json& d) { d["links"][1]["m"] = -17.4; }),
                 "links[1].m (joint 2): expected a mass >= 0 kg, found -17.4"),
      robot_file(
          "a mass of 1e999 (inf)",
          robot([](json&) {}).replace(robot([](json&) {}).find("\"m\":17.4"), 8, "\"m\":1e999"),
          "robot file: expected valid JSON, found [json.exception.out_of_range.406] number "
          "overflow parsing '1e999'"),
      robot_file("a zero gear ratio", robot([](json& d) { d["links"][4]["G"] = 0; }),
                 "links[4].G (joint 5): expected a non-zero gear ratio, found 0"),
      robot_file("reversed joint limits", robot([](json& d) {
                   d["links"][0]["qlim"] = {1, -1};
                 }),
                 "links[0].qlim (joint 1): expected lower limit < upper limit, found [1, -1]"),
      robot_file("a prismatic joint",
                 robot([](json& d) { d["links"][4]["joint_type"] = "prismatic"; }),
                 "links[4].joint_type: expected \"revolute\" (the only supported joint), found "
                 "\"prismatic\""),
      robot_file("a name nested 100000 deep",
                 "{\"name\": " + std::string(100000, '[') + std::string(100000, ']') + "}",
                 "name: expected a string, found an array of 1 item"),
      robot_file(
          "a tool that is not rigid", robot([](json& d) {
            d["tool"] = {{2, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
          }),
          "tool: expected a rigid homogeneous transform (orthonormal rotation, last row 0 0 0 1), "
          "found rotation orthogonality error 3"),
      {"a missing robot file",
       {"dynamics", "--robot", "{dir}/none.json", "--pose", "qz"},
       {},
       2,
       "--robot: expected a readable file, found \"{dir}/none.json\" (No such file or directory)"},
      {"an unreachable start pose (short upper arm)",
       {"simulate", "--case", "1", "--robot", "{dir}/r.json"},
       {{"r.json", robot([](json& d) { d["links"][1]["a"] = 0.05; })}},
       2,
       "trajectory: expected a start pose the arm can reach, found t = 0 s, position (0.2800, "
       "-0.1500, 0.0000) m unreachable (pose: expected a wrist centre within reach of the upper "
       "arm and forearm, found position (0.28, -0.15, 0) m (wrist centre 0.28 m from the "
       "shoulder; reach 0.3823 to 0.4823 m))"},
      {"an arm that is not PUMA-like",
       {"simulate", "--case", "1", "--robot", "{dir}/r.json"},
       {{"r.json", robot([](json& d) { d["links"][1]["alpha"] = 0.3; })}},
       2,
       "robot: expected a PUMA-like arm for inverse kinematics ..."},
      // --- command-line values
      {"3 joint angles",
       {"dynamics", "--q", "1,2,3"},
       {},
       2,
       "--q: expected 6 comma-separated numbers, found 3 in \"1,2,3\""},
      {"a NaN joint angle",
       {"dynamics", "--q", "nan,1,1,1,1,1"},
       {},
       2,
       "--q: expected finite numbers, found nan at position 1"},
      {"an infinite velocity",
       {"dynamics", "--q", "0,0,0,0,0,0", "--qd", "0,inf,0,0,0,0"},
       {},
       2,
       "--qd: expected finite numbers, found inf at position 2"},
      {"a number beyond double",
       {"dynamics", "--q", "0,0,1e999,0,0,0"},
       {},
       2,
       "--q: expected finite numbers, found 1e999 at position 3 (out of the range of a double)"},
      {"an empty item",
       {"dynamics", "--q", "1,,2,3,4,5"},
       {},
       2,
       "--q: expected comma-separated numbers, found an empty item at position 2 in "
       "\"1,,2,3,4,5\""},
      {"a word",
       {"dynamics", "--q", "0,0,zero,0,0,0"},
       {},
       2,
       "--q: expected comma-separated numbers, found \"zero\" at position 3"},
      {"velocities whose dynamics overflow",
       {"dynamics", "--q", "0,0,0,0,0,0", "--qd", "1e200,0,0,0,0,0"},
       {},
       2,
       "--q, --qd: expected a state and robot whose dynamics are finite in double precision, "
       "found a non-finite tau, coriolis, jdot_qd (the values overflow)"},
      {"a robot whose dynamics overflow at a named pose",
       {"dynamics", "--pose", "qn", "--robot", "{dir}/heavy.json"},
       {{"heavy.json", robot([](json& d) { d["links"][1]["m"] = 1e308; })}},
       2,
       "--pose qn, --robot {dir}/heavy.json: expected a state and robot whose dynamics are finite "
       "in double precision, found a non-finite ..."},
      {"several base cases when the sweep sets case",
       {"sweep", "--config", "{dir}/s.toml", "--print-plan"},
       {{"s.toml", "[base.run]\ncases = [1, 2]\n[axes]\ncase = [3]\n"}},
       2,
       "base.run.cases: expected no cases in [base] when the sweep sets case (each run is one "
       "case), found [1, 2]"},
      {"no state",
       {"dynamics"},
       {},
       2,
       "--q: expected 6 comma-separated joint angles (or --pose NAME), found nothing"},
      {"an unknown pose",
       {"dynamics", "--pose", "nope"},
       {},
       2,
       "--pose: expected one of qz, qr, qs, qn, qn_unittest, found \"nope\""},
      {"a negative gain",
       {"simulate", "--case", "1", "--kp", "-5"},
       {},
       2,
       "--kp: expected gains > 0, found -5"},
      {"a zero gain",
       {"simulate", "--case", "1", "--kv", "0"},
       {},
       2,
       "--kv: expected gains > 0, found 0"},
      {"five gains",
       {"simulate", "--case", "1", "--kp", "1,2,3,4,5"},
       {},
       2,
       "--kp: expected 1 number (all axes) or 6 comma-separated numbers, found 5 in \"1,2,3,4,5\""},
      {"case 0",
       {"simulate", "--case", "0"},
       {},
       2,
       "--case: expected an integer in 1..4, found 0"},
      {"a zero servo period (flag)",
       {"simulate", "--case", "1", "--servo-period", "0"},
       {},
       2,
       "--servo-period: expected a finite period > 0 s, found 0"},
      {"a servo period that does not divide 10 ms",
       {"simulate", "--case", "1", "--servo-period", "0.003"},
       {},
       2,
       "--servo-period: expected a period that divides the sample period 0.01 s, found 0.003"},
      {"a servo period of 1 ns",
       {"simulate", "--case", "1", "--servo-period", "1e-9"},
       {},
       2,
       "--servo-period: expected at most 10000000 integrator steps per run (total_time_s / "
       "servo_period_s * substeps), found 1e-09 (5e+09 steps)"},
      {"a NaN servo period",
       {"simulate", "--case", "1", "--servo-period", "nan"},
       {},
       2,
       "--servo-period: expected a finite number, found nan"},
      {"zero substeps (flag)",
       {"simulate", "--case", "1", "--substeps", "0"},
       {},
       2,
       "--substeps: expected an integer in 1..1000, found 0"},
      {"an unknown integrator (flag)",
       {"simulate", "--case", "1", "--integrator", "rk5"},
       {},
       2,
       "--integrator: expected rk4 or euler, found \"rk5\""},
      {"a negative thread count",
       {"tune", "--threads", "-1", "--print-config"},
       {},
       2,
       "--threads: expected an integer in 0..1024, found -1"},
      {"a negative seed (flag)",
       {"tune", "--seed", "-1", "--print-config"},
       {},
       2,
       "--seed: expected an integer in 0..9223372036854775807, found -1"},
      {"case 7 (flag)",
       {"tune", "--case", "7", "--print-config"},
       {},
       2,
       "--case: expected an integer in 1..4, found 7"},
      {"population 1 (flag)",
       {"tune", "--population", "1", "--print-config"},
       {},
       2,
       "--population: expected an integer in 2..1000000, found 1"},
      {"population 10^9 (flag)",
       {"tune", "--population", "1000000000", "--print-config"},
       {},
       2,
       "--population: expected an integer in 2..1000000, found 1000000000"},
      {"10^9 generations (flag)",
       {"tune", "--generations", "1000000000", "--print-config"},
       {},
       2,
       "--generations: expected an integer in 1..10000000, found 1000000000"},
      {"a word for a count",
       {"tune", "--population", "abc"},
       {},
       2,
       "--population: expected an integer in 2..1000000, found abc"},
      // --- empty arguments: refused by name, never taken as "the default"
      {"an empty --resume",
       {"tune", "--resume", ""},
       {},
       2,
       "--resume: expected a value, found an empty string"},
      {"an empty --config",
       {"tune", "--config", "", "--print-config"},
       {},
       2,
       "--config: expected a value, found an empty string"},
      {"an empty tune --out",
       {"tune", "--out", ""},
       {},
       2,
       "--out: expected a value, found an empty string"},
      {"an empty simulate --out",
       {"simulate", "--case", "1", "--out", ""},
       {},
       2,
       "--out: expected a value, found an empty string"},
      {"an empty --robot",
       {"dynamics", "--pose", "qz", "--robot", ""},
       {},
       2,
       "--robot: expected a value, found an empty string"},
      {"an empty report directory",
       {"report", ""},
       {},
       2,
       "DIR: expected a value, found an empty string"},
      {"an empty sweep --config",
       {"sweep", "--config", "", "--print-plan"},
       {},
       2,
       "--config: expected a value, found an empty string"},
      // --- numbers past the range of a double
      {"a gain past the largest double",
       {"simulate", "--case", "1", "--kp", "1.8e308"},
       {},
       2,
       "--kp: expected finite numbers, found 1.8e308 at position 1 (out of the range of a double)"},
      // --- the same bounds on every command
      {"100000 threads for verify",
       {"verify", "--threads", "100000"},
       {},
       2,
       "--threads: expected an integer in 0..1024, found 100000"},
      // --- sweep files that are not files, or too large
      {"an endless sweep file",
       {"sweep", "--config", "/dev/zero", "--print-plan"},
       {},
       2,
       "--config: expected a regular file, found \"/dev/zero\" (a character device)"},
      {"a 17 MiB sweep file",
       {"sweep", "--config", "{dir}/big.toml", "--print-plan"},
       {{"big.toml", std::string(17u << 20, '#')}},
       2,
       "--config: expected a file of at most 16777216 bytes, found \"{dir}/big.toml\" (17825792 "
       "bytes)"},
      {"an endless robot file",
       {"dynamics", "--pose", "qz", "--robot", "/dev/zero"},
       {},
       2,
       "--robot: expected a regular file, found \"/dev/zero\" (a character device)"},
      {"an unknown flag",
       {"tune", "--populaton", "5"},
       {},
       2,
       "The following arguments were not expected: 5 --populaton"},
      {"an unknown command",
       {"tuen"},
       {},
       2,
       "tuen: expected a command (dynamics, simulate, tune, scan, verify..."},
      {"no command", {}, {}, 2, "A subcommand is required"},
      {"a setting with --resume",
       {"tune", "--resume", "{dir}", "--seed", "3"},
       {},
       2,
       "--seed excludes --resume"},
      {"a resume of a directory without a run",
       {"tune", "--resume", "{dir}"},
       {},
       2,
       "--resume: expected a run directory with config.toml, found \"{dir}\" (no config.toml: a "
       "run stopped before writing it has nothing to resume; run its original command again)"},
      {"a missing golden directory",
       {"verify", "--golden", "{dir}/none"},
       {},
       2,
       "--golden: expected a directory of golden runs, found \"{dir}/none\""},
      // --- output directories that cannot be written
      {"an output path that is a file",
       {"tune", "--out", "{dir}/file", "--quiet"},
       {{"file", "x"}},
       2,
       "--out: expected a directory, found \"{dir}/file\" is a file"},
      {"an output path under a file",
       {"tune", "--out", "{dir}/file/run", "--quiet"},
       {{"file", "x"}},
       2,
       "--out: expected a directory that can be created, found \"{dir}/file/run\" (Not a "
       "directory)"},
      {"an output path in /proc",
       {"simulate", "--case", "1", "--out", "/proc/vssga-test/out"},
       {},
       2,
       "--out: expected a directory that can be created, found \"/proc/vssga-test/out\" (No such "
       "file or directory)"},
      {"a used output directory",
       {"tune", "--out", "{dir}", "--quiet"},
       {{"old.txt", "x"}},
       2,
       "--out: expected a new or empty directory (or --force to overwrite), found \"{dir}\" "
       "already exists"},
  };
  append_sweep_and_report_inputs(c);
  append_number_inputs(c);
  return c;
}

}  // namespace

TEST_CASE(
    "cli catalogue: every bad input exits 2 with one line naming field, expectation and value") {
  const std::vector<BadInput> inputs = catalogue();
  int tried = 0;
  for (const BadInput& input : inputs) {
    test::TempTree dir("catalogue");
    for (const auto& [name, content] : input.files) (void)dir.write(name, content);
    std::vector<std::string> args;
    for (const std::string& a : input.args) args.push_back(substituted(a, dir.path().string()));
    const test::RunResult r = test::run_vssga(args);
    ++tried;
    INFO("input: " << std::string(input.what));
    INFO("stderr: " << r.err);
    CHECK_FALSE(test::has_sanitizer_report(r.err));
    CHECK_MESSAGE(r.status == input.status, r.describe());
    std::string expected = "vssga: error: " + substituted(input.message, dir.path().string());
    std::string first_line = r.err.substr(0, r.err.find('\n'));
    // CLI11's own errors carry a usage hint on the same line.
    const std::string hint = " (vssga <command> --help lists the options)";
    if (first_line.size() > hint.size() &&
        first_line.compare(first_line.size() - hint.size(), hint.size(), hint) == 0) {
      first_line.resize(first_line.size() - hint.size());
    }
    if (expected.size() > 3 && expected.compare(expected.size() - 3, 3, "...") == 0) {
      expected.resize(expected.size() - 3);
      CHECK(first_line.substr(0, expected.size()) == expected);
    } else {
      CHECK(first_line == expected);
    }
    // Exactly one line, nothing on stdout.
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.out.empty());
  }
  MESSAGE("bad inputs tried: " << tried);
}

TEST_CASE("inputs: sweep --print-plan --shard i/n prints the runs that shard runs, no others") {
  test::TempTree dir("print-plan-shard");
  const std::string spec =
      dir.write("s.toml", "[axes]\ncase = [1, 2, 3]\nseed = [1, 2]\n").string();
  const test::RunResult whole = test::run_vssga({"sweep", "--config", spec, "--print-plan"});
  REQUIRE_MESSAGE(whole.status == 0, whole.err);
  std::istringstream all(whole.out);
  std::vector<std::string> lines;
  for (std::string line; std::getline(all, line);) lines.push_back(line);
  REQUIRE(lines.size() == 7);  // the header and 6 runs
  for (int i = 0; i < 3; ++i) {
    const test::RunResult shard = test::run_vssga(
        {"sweep", "--config", spec, "--print-plan", "--shard", fmt::format("{}/3", i)});
    REQUIRE_MESSAGE(shard.status == 0, shard.err);
    // Before, every shard printed all six runs.
    CHECK(shard.out == fmt::format("{}\n{}\n{}\n", lines[0], lines[1 + i], lines[4 + i]));
  }
  // A shard with no run prints the header alone.
  const test::RunResult empty =
      test::run_vssga({"sweep", "--config", spec, "--print-plan", "--shard", "7/8"});
  CHECK(empty.out == lines[0] + "\n");
  // And merge, which takes every shard's runs, refuses a --shard it would ignore.
  const test::RunResult merge =
      test::run_vssga({"sweep", "--shard", "1/3", "merge", (dir.path() / "a").string(),
                       (dir.path() / "b").string()});
  CHECK(merge.status == 2);
  CHECK(
      merge.err.starts_with("vssga: error: --shard: expected no option of vssga sweep before "
                            "merge"));
}

#ifdef VSSGA_HAVE_PAGMO
namespace fs = std::filesystem;

TEST_CASE(
    "inputs: tune --algorithm runs a pagmo baseline from the plugin; bad names and "
    "VSS-GA-only settings are refused by name") {
  test::TempTree dir("algorithm");
  const fs::path config = dir.write("c.toml",
                                    "[run]\ncases = [1]\n[ga]\npopulation = 8\ngenerations = 2\n"
                                    "[trajectory]\ntotal_time_s = 0.5\nramp_time_s = 0.125\n");
  const test::RunResult ok =
      test::run_vssga({"tune", "--config", config.string(), "--algorithm", "pso_gen", "--out",
                       (dir.path() / "run").string(), "--quiet"});
  REQUIRE_MESSAGE(ok.status == 0, ok.err);
  const std::string best = test::read_file(dir.path() / "run" / "case1" / "best.json");
  CHECK(best.find("\"algorithm\": \"pso_gen\"") != std::string::npos);

  const test::RunResult unknown =
      test::run_vssga({"tune", "--config", config.string(), "--algorithm", "nsga9", "--out",
                       (dir.path() / "bad").string(), "--quiet"});
  CHECK(unknown.status == 2);
  CHECK(unknown.err.find("ga.algorithm") != std::string::npos);
  CHECK(unknown.err.find("cmaes") != std::string::npos);

  const fs::path vss = dir.write("v.toml", test::tiny_tune_config(8, 2));
  const test::RunResult refused =
      test::run_vssga({"tune", "--config", vss.string(), "--algorithm", "cmaes", "--out",
                       (dir.path() / "vss").string(), "--quiet"});
  CHECK(refused.status == 2);
  CHECK(refused.err.find("vss.") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path() / "vss"));
}

TEST_CASE(
    "inputs: a baseline's progress lines (stderr not a terminal) count evaluations against the "
    "budget, one per population's worth: 7 for sea's 61 generations") {
  test::TempTree dir("baseline-progress");
  const fs::path config =
      dir.write("c.toml",
                "[run]\ncases = [1]\n[ga]\npopulation = 10\ngenerations = 6\nalgorithm = "
                "\"sea\"\n[trajectory]\ntotal_time_s = 0.5\nramp_time_s = 0.125\n");
  const test::RunResult r = test::run_vssga(
      {"tune", "--config", config.string(), "--out", (dir.path() / "run").string()});
  REQUIRE_MESSAGE(r.status == 0, r.err);
  std::vector<std::string> progress;
  std::istringstream err(r.err);
  for (std::string line; std::getline(err, line);) {
    CHECK(line.find(" | gen ") == std::string::npos);
    if (line.find("case 1 | eval ") != std::string::npos) progress.push_back(line);
  }
  REQUIRE(progress.size() == 7);
  for (std::size_t i = 0; i < progress.size(); ++i) {
    INFO(progress[i]);
    CHECK(progress[i].find(fmt::format("case 1 | eval {}/70 | best Ev ", 10 * (i + 1))) !=
          std::string::npos);
  }
}
#endif
