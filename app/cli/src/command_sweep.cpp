#include "vssga/app/cli/command_sweep.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include "vssga/app/cli/option_checks.hpp"
#include "vssga/app/cli/stop_signals.hpp"
#include "vssga/app/io/text_file.hpp"
#include "vssga/app/report/sweep_report.hpp"
#include "vssga/app/sweep/sweep_merge.hpp"
#include "vssga/app/sweep/sweep_runner.hpp"
#include "vssga/app/sweep/sweep_spec.hpp"
#include "vssga/app/tune/robot_source.hpp"
#include "vssga/app/tune/tune_runner.hpp"
#include "vssga/core/error.hpp"
#ifdef VSSGA_HAVE_MPI
#include "vssga/app/sweep/sweep_mpi.hpp"
#endif

namespace vssga::app {
namespace {

struct SweepArguments {
  std::string config, out, shard, mpi = "auto";
  std::int64_t threads = 0, jobs = 0;
  bool quiet = false, force = false, print_plan = false, lockstep = false;
  std::string merge_out;
  std::vector<std::string> merge_inputs;
};

/// Started by mpirun (Open MPI), srun (PMIx/PMI) or another PMI launcher.
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

int run_sweep_command(const SweepArguments& args) {
  if (args.config.empty())
    throw core::InputError("--config", "a sweep file (vssga sweep --config FILE --out DIR)",
                           "none");
  if (args.quiet) spdlog::set_level(spdlog::level::warn);
  SweepOptions options;
  options.jobs = static_cast<std::size_t>(args.jobs);
  options.threads = static_cast<std::size_t>(args.threads);
  options.quiet = args.quiet;
  options.force = args.force;
  options.lockstep = args.lockstep;
  if (!args.shard.empty()) options.shard = parse_shard(args.shard, "--shard");
  if (args.mpi != "auto" && args.mpi != "on" && args.mpi != "off") {
    throw core::InputError("--mpi", "auto, on or off", fmt::format("\"{}\"", args.mpi));
  }
  if (args.print_plan) {
    const SweepPlan plan =
        parse_sweep(read_text_file(args.config, "--config", kMaxInputFileBytes), args.config);
    // The runs this command would run: a preview honours the selection (--shard) as the run.
    std::cout << plan_csv_of(plan, options.shard);
    return 0;
  }
  if (args.out.empty())
    throw core::InputError("--out", "a sweep directory (vssga sweep --config FILE --out DIR)",
                           "none");
  options.stop = install_stop_signal_handlers(
      "rerun the same command to resume the sweep (finished runs are kept, the runs in flight "
      "continue from their last checkpoint)");
  const bool mpi = args.mpi == "on" || (args.mpi == "auto" && launched_by_mpi());
  if (mpi && args.lockstep) {
    // Each rank runs one run at a time: there is nobody to meet.
    throw core::InputError("--lockstep", "a sweep in one process (without MPI)",
                           "a sweep under MPI, one run at a time per rank");
  }
  if (mpi) {
#ifdef VSSGA_HAVE_MPI
    return run_sweep_mpi(args.config, args.out, options);
#else
    throw core::InputError(
        args.mpi == "on" ? "--mpi" : "mpirun",
        "a vssga built with MPI (install libopenmpi-dev, configure with -DVSSGA_MPI=ON)",
        "a build without MPI");
#endif
  }
  const std::string text = read_text_file(args.config, "--config", kMaxInputFileBytes);
  const SweepPlan plan = parse_sweep(text, args.config);
  return run_sweep(plan, text, args.out, options).status;
}

/// Runs `f`, turning std::bad_alloc (a memory limit such as ulimit -v, or a machine out of
/// memory) and a thread that cannot be started into an InputError naming the resource: an
/// environment fault, exit 2, not a bug.
template <class F>
void out_of_memory_named(const char* command, F&& f) {
  try {
    f();
  } catch (const std::bad_alloc&) {
    throw core::InputError("memory",
                           fmt::format("enough memory for vssga {} (ulimit -v?)", command),
                           "out of memory (std::bad_alloc)");
  } catch (const std::system_error& e) {
    // A thread that cannot be started: EAGAIN (a memory or process limit) or ENOMEM.
    if (e.code() != std::errc::resource_unavailable_try_again &&
        e.code() != std::errc::not_enough_memory) {
      throw;
    }
    throw core::InputError(
        "threads",
        fmt::format("memory and processes to start the threads of vssga {} (ulimit -v, -u?)",
                    command),
        e.what());
  }
}

}  // namespace

void register_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArguments>();
  CLI::App* cmd = app.add_subcommand("sweep",
                                     "Run every run of a sweep file (axes x seeds x VSS on/off "
                                     "...), resumable, sharded or under mpirun");
  cmd->add_option("--config", args->config,
                  "sweep file: [base] tune settings, [axes] lists, [[runs]] (docs/SWEEPS.md)");
  cmd->add_option("--out", args->out, "sweep directory (created; rerun on it to resume)");
  // The same bounds as tune's --threads, checked by CLI11 before anything is read or written.
  cmd->add_option("--threads", args->threads,
                  "evaluator threads per run (0: the cores divided among the runs in flight)")
      ->transform(in_range(kThreadsRange));
  cmd->add_option("--jobs", args->jobs, "runs in flight at once (0: one per core); 1 under MPI")
      ->transform(in_range(kThreadsRange));
  cmd->add_option("--shard", args->shard, "i/n: only the runs whose index modulo n is i");
  cmd->add_option("--mpi", args->mpi, "auto (when started by mpirun/srun), on or off")
      ->capture_default_str();
  cmd->add_flag("--force", args->force,
                "discard run directories of another configuration (changed sweep file)");
  cmd->add_flag("--lockstep", args->lockstep,
                "pagmo runs that evaluate one point at a time (de, sade, sga, cmaes, xnes) wait "
                "for the runs in flight of the same case and share SIMD lanes with them: the "
                "same results, faster with many --jobs (docs/SWEEPS.md)");
  cmd->add_flag("--print-plan", args->print_plan,
                "print run_index,run_id,config_hash of every run and exit");
  cmd->add_flag("--quiet", args->quiet, "warnings and errors only");

  CLI::App* merge = cmd->add_subcommand(
      "merge",
      "Merge sweep directories of one plan (e.g. shards) into OUT: the unsharded sweep's results");
  merge
      ->add_option("OUT", args->merge_out,
                   "merged sweep directory (new, empty, or a sweep directory)")
      ->required();
  merge->add_option("DIR", args->merge_inputs, "sweep directories to merge")->required();
  merge->add_flag("--quiet", args->quiet, "warnings and errors only");
  merge->add_flag("--force", args->force,
                  "merge into an OUT that holds a sweep of another plan (its plan replaced, its "
                  "runs of other configurations discarded)");
  merge->callback([args, cmd] {
    // Options of `vssga sweep` typed before `merge` (CLI11 gives them to sweep) would be
    // ignored: refused, so that `sweep --config X --out Y merge A B` does not merge into A
    // while the user believes Y was written. --quiet and --force mean the same on both.
    for (const CLI::Option* option : cmd->get_options()) {
      const std::string name = option->get_name();
      if (option->count() == 0 || name == "--quiet" || name == "--force") continue;
      throw core::InputError(name,
                             "no option of vssga sweep before merge but --quiet and --force (vssga "
                             "sweep merge OUT DIR...)",
                             fmt::format("{} before merge", name));
    }
    if (args->quiet) spdlog::set_level(spdlog::level::warn);
    std::vector<std::filesystem::path> inputs(args->merge_inputs.begin(), args->merge_inputs.end());
    out_of_memory_named("sweep merge", [&] {
      (void)merge_sweeps(args->merge_out, inputs, args->quiet, args->force);
    });
  });

  cmd->callback([args, merge] {
    if (merge->parsed()) return;
    int status = 0;
    out_of_memory_named("sweep", [&] { status = run_sweep_command(*args); });
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

void register_report_command(CLI::App& app) {
  struct ReportArguments {
    std::string dir;
    bool quiet = false;
    std::string arms, reference;
    bool mixed_boxes = false;
    std::vector<std::string> with;
  };
  auto args = std::make_shared<ReportArguments>();
  CLI::App* cmd = app.add_subcommand("report",
                                     "Write DIR/report.md and plots for a sweep: VSS on against "
                                     "off, Mann-Whitney tests, best per case");
  cmd->add_option("DIR", args->dir, "sweep directory (with results.csv and runs/)")->required();
  cmd->add_flag("--quiet", args->quiet, "do not print the report");
  cmd->add_option("--arms", args->arms,
                  "compare every value of this axis (e.g. vss_space, algorithm; the runs with VSS "
                  "off are one more arm): medians, IQR, Mann-Whitney U against --reference with "
                  "Holm correction, convergence against generation and evaluations, best gains, "
                  "per case");
  cmd->add_option("--reference", args->reference,
                  "the arm the others are tested against (default: the VSS-GA for --arms "
                  "algorithm, else VSS off, else the first)");
  cmd->add_flag("--mixed-boxes", args->mixed_boxes,
                "with --arms: test arms whose runs searched different boxes of gains (refused "
                "otherwise, naming them); the report's first lines state the difference");
  cmd->add_option("--with", args->with,
                  "another sweep directory whose runs are reported with DIR's (repeatable; the "
                  "same results.csv columns and [base], no run twice), e.g. more seeds of the "
                  "same arms; the report is written to DIR")
      ->allow_extra_args(false);  // one directory per --with: DIR may follow it
  cmd->callback([args] {
    if (!args->reference.empty() && args->arms.empty()) {
      throw core::InputError("--reference", "--arms AXIS with it", "--reference alone");
    }
    if (args->mixed_boxes && args->arms.empty()) {
      throw core::InputError("--mixed-boxes", "--arms AXIS with it", "--mixed-boxes alone");
    }
    const std::vector<std::filesystem::path> with(args->with.begin(), args->with.end());
    // A stop kills the gnuplot in hand (its temporary image removed) and leaves report.md as
    // it was: the report writers give up before they write it.
    const PlotOptions plots{
        install_stop_signal_handlers("report.md is as it was; plots/ may hold a temporary image"),
        {}};
    std::filesystem::path report;
    try {
      report = args->arms.empty()
                   ? write_sweep_report(args->dir, plots, with)
                   : write_sweep_report(args->dir,
                                        ReportArms{args->arms, args->reference, args->mixed_boxes},
                                        plots, with);
    } catch (const StopRequested&) {
      exit_if_stopped(plots.stop, "report", "report.md is as it was; run the same command again");
      throw;
    }
    if (!args->quiet) std::cout << read_text_file(report.string(), "report", kMaxRunFileBytes);
  });
}

}  // namespace vssga::app
