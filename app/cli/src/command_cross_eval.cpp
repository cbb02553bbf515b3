#include "vssga/app/cli/command_cross_eval.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "vssga/app/cli/cli_values.hpp"
#include "vssga/app/cli/option_checks.hpp"
#include "vssga/app/cli/stop_signals.hpp"
#include "vssga/app/io/output_directory.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/tune/cross_evaluation.hpp"
#include "vssga/app/tune/tune_config.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/error.hpp"

namespace vssga::app {
namespace {

struct CrossEvalArguments {
  std::vector<std::string> gains;
  std::string config_file;
  std::size_t threads = 0;
  std::optional<int> lanes;
  std::string out;
};

int run_cross_eval(const CrossEvalArguments& args) {
  const TuneConfig config = parse_tune_config(
      read_text_file(args.config_file, "--config", kMaxInputFileBytes), args.config_file);
  std::vector<NamedGains> gains;
  std::vector<std::string> source;  // the file of each gain set, for the refusal below
  for (const std::string& file : args.gains) {
    for (NamedGains& g : read_gain_sets(file)) {
      // The names are matrix.csv's rows: two rows of one name could not be told apart.
      const auto same = std::find_if(gains.begin(), gains.end(),
                                     [&g](const NamedGains& h) { return h.name == g.name; });
      if (same != gains.end()) {
        throw core::InputError(
            "--gains", "gain sets of distinct names (the rows of matrix.csv)",
            fmt::format("\"{}\" twice, from {} and {}", g.name,
                        source[static_cast<std::size_t>(same - gains.begin())], file));
      }
      gains.push_back(std::move(g));
      source.push_back(file);
    }
  }
  const int lanes = run_lanes(config, args.lanes, "--lanes");
  // Created only once everything is known to be valid: a refused run leaves nothing behind.
  const std::filesystem::path dir = prepare_output_directory(args.out, "--out", true);
  const StopToken stop = install_stop_signal_handlers("cross-eval writes nothing more");
  const CrossEvaluation result = cross_evaluate(config, gains, args.threads, lanes, stop);
  if (stop.stop_requested()) {
    std::cerr << "vssga: cross-eval stopped by a signal; nothing written\n";
    return 130;
  }
  write_cross_evaluation(dir, result, PlotOptions{stop, {}});
  const std::size_t n = result.columns.size();
  std::cout << fmt::format("{} gain sets x {} scenarios\n", result.rows.size(), n);
  for (std::size_t r = 0; r < result.rows.size(); ++r) {
    std::size_t worst = 0;
    for (std::size_t c = 1; c < n; ++c) {
      if (result.ev[r * n + c] > result.ev[r * n + worst]) worst = c;
    }
    std::cout << fmt::format("  {}: worst Ev {:.6g} on {}\n", result.rows[r],
                             result.ev[r * n + worst], result.columns[worst]);
  }
  std::cout << "  wrote " << (dir / "matrix.csv").string()
            << ", relative.csv and the heat map cross_eval.{png,svg}\n";
  return 0;
}

}  // namespace

void register_cross_eval_command(CLI::App& app) {
  auto args = std::make_shared<CrossEvalArguments>();
  CLI::App* cmd = app.add_subcommand(
      "cross-eval",
      "gain sets on a set of scenarios: a matrix of Ev (rows: gain sets, columns: scenarios) "
      "and a heat map relative to each scenario's best");
  cmd->add_option("--gains", args->gains,
                  "gain files: a run's best.json, or TOML [[gains]] tables (name, kp, kv)")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--config", args->config_file,
                  "tune configuration whose [[scenarios]] and [[validation]] are the columns (or, "
                  "without scenarios, its run.cases)")
      ->required();
  cmd->add_option("--threads", args->threads, "evaluator threads (default: all cores)")
      ->transform(in_range(kThreadsRange));
  cmd->add_option("--lanes", args->lanes, "gain sets per SIMD batch: 0 automatic, 1, 2, 4, 8")
      ->transform(in_range(kLanesRange));
  cmd->add_option("--out", args->out, "output directory (matrix.csv, relative.csv, cross_eval.*)")
      ->required();
  cmd->callback([args] {
    const int status = run_cross_eval(*args);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

}  // namespace vssga::app
