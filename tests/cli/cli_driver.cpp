#include "cli_driver.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "vssga/app/tune/checkpoint.hpp"
#include "vssga/app/tune/tune_config.hpp"

extern char** environ;

namespace vssga::test {
namespace fs = std::filesystem;

std::string RunResult::describe() const {
  if (timed_out) return fmt::format("timed out after {:.1f} s", seconds);
  if (signal != 0) return fmt::format("killed by signal {}", signal);
  return fmt::format("exit {}", status);
}

std::string vssga_binary() {
  return VSSGA_BINARY;
}

bool has_sanitizer_report(const std::string& err) {
  return err.find("Sanitizer") != std::string::npos ||
         err.find("runtime error:") != std::string::npos;
}

namespace {

fs::path unique_path(const std::string& stem) {
  static int counter = 0;
  return fs::temp_directory_path() / fmt::format("vssga-cli-{}-{}-{}", stem, ::getpid(), counter++);
}

std::vector<std::string> environment_with(const std::vector<std::string>& overrides) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    const bool replaced =
        std::any_of(overrides.begin(), overrides.end(),
                    [&](const std::string& o) { return o.substr(0, o.find('=')) == name; });
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), overrides.begin(), overrides.end());
  return env;
}

}  // namespace

Process::Process(const std::vector<std::string>& args, const RunOptions& options)
    : options_(options), out_path_(unique_path("out")), err_path_(unique_path("err")) {
  std::vector<std::string> argv;
  if (options.file_size_limit_blocks || options.memory_limit_kib) {
    // posix_spawn cannot set a resource limit: let a shell do it, then exec vssga.
    std::string limits;
    if (options.file_size_limit_blocks)
      limits += fmt::format("ulimit -f {} && ", *options.file_size_limit_blocks);
    if (options.memory_limit_kib)
      limits += fmt::format("ulimit -v {} && ", *options.memory_limit_kib);
    argv = {"/bin/sh", "-c", limits + "exec \"$0\" \"$@\"", vssga_binary()};
  } else {
    argv = {vssga_binary()};
  }
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c_argv;
  for (std::string& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  std::vector<std::string> env = environment_with(options.environment);
  std::vector<char*> c_env;
  for (std::string& e : env) c_env.push_back(e.data());
  c_env.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (options.working_directory) {
    posix_spawn_file_actions_addchdir_np(&actions, options.working_directory->c_str());
  }
  // The child starts with default dispositions and an empty mask whatever the test runner set.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t all, none;
  sigfillset(&all);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attributes, &all);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  start_ = std::chrono::steady_clock::now();
  const int error =
      posix_spawn(&pid_, c_argv[0], &actions, &attributes, c_argv.data(), c_env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (error != 0)
    throw std::runtime_error(fmt::format("posix_spawn {}: {}", c_argv[0], std::strerror(error)));
}

Process::~Process() {
  if (!reaped_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    (void)poll(true);
  }
  std::error_code ec;
  fs::remove(out_path_, ec);
  fs::remove(err_path_, ec);
}

bool Process::poll(bool block_until_deadline) {
  if (reaped_) return true;
  while (true) {
    int status = 0;
    rusage usage{};
    const pid_t done = ::wait4(pid_, &status, WNOHANG, &usage);
    if (done == pid_) {
      reaped_ = true;
      result_.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      result_.max_rss_kib = usage.ru_maxrss;
      if (WIFEXITED(status)) result_.status = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) result_.signal = WTERMSIG(status);
      return true;
    }
    if (!block_until_deadline) return false;
    if (std::chrono::steady_clock::now() - start_ > options_.timeout) {
      result_.timed_out = true;
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      reaped_ = true;
      result_.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

bool Process::running() {
  return !poll(false);
}

void Process::send(int signal) const {
  if (!reaped_) ::kill(pid_, signal);
}

RunResult Process::wait() {
  (void)poll(true);
  result_.out = read_file(out_path_);
  result_.err = read_file(err_path_);
  return result_;
}

RunResult run_vssga(const std::vector<std::string>& args, const RunOptions& options) {
  Process process(args, options);
  return process.wait();
}

TempTree::TempTree(const std::string& name) : path_(unique_path(name)) {
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempTree::~TempTree() {
  std::error_code ec;
  // Tests make directories read-only; give the owner its rights back before removing.
  for (auto it = fs::recursive_directory_iterator(path_, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
  }
  fs::remove_all(path_, ec);
}

fs::path TempTree::write(const std::string& relative, const std::string& content) const {
  const fs::path path = path_ / relative;
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
  return path;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) out.push_back(fs::relative(entry.path(), dir).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

bool ends_with(const std::string& text, std::string_view suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Why the file is not complete, or empty when it is.
std::string check_file(const fs::path& path, const std::string& config_hash) {
  const std::string name = path.filename().string();
  const std::string text = read_file(path);
  const std::string extension = path.extension().string();
  try {
    if (name == ".vssga.lock" || name == ".sweep.lock")
      return text.empty() ? "" : "a lock file with content";
    if (extension == ".json") {
      const nlohmann::json parsed = nlohmann::json::parse(text);
      (void)parsed;
    } else if (extension == ".toml") {
      const toml::table parsed = toml::parse(text);
      (void)parsed;
    } else if (extension == ".vck") {
      // A checkpoint names its case: the folder it lies in ("case3").
      const std::string folder = path.parent_path().filename().string();
      const int case_number = folder.rfind("case", 0) == 0 ? std::stoi(folder.substr(4)) : 0;
      (void)app::parse_checkpoint(text, name, {config_hash, case_number});
    } else if (extension == ".csv") {
      if (text.empty() || text.back() != '\n') return "a CSV without its final newline";
      std::istringstream lines(text);
      std::string line;
      std::getline(lines, line);
      const auto columns = std::count(line.begin(), line.end(), ',');
      while (std::getline(lines, line)) {
        if (std::count(line.begin(), line.end(), ',') != columns)
          return "a CSV row of another width";
      }
    } else if (extension == ".md") {
      if (text.empty() || text.back() != '\n') return "a Markdown file without its final newline";
    } else if (extension == ".png") {
      // Signature first, the IEND chunk (and its CRC) last.
      if (text.rfind("\x89PNG", 0) != 0 ||
          !ends_with(text, std::string("IEND\xae\x42\x60\x82", 8))) {
        return "a PNG without its signature or IEND chunk";
      }
    } else if (extension == ".svg") {
      if (text.find("</svg>") == std::string::npos) return "an SVG without </svg>";
    } else {
      return "a file of an unexpected kind";
    }
  } catch (const std::exception& e) {
    return fmt::format("does not parse: {}", e.what());
  }
  return "";
}

}  // namespace

std::vector<std::string> incomplete_files(const fs::path& dir) {
  std::vector<std::string> bad;
  for (const std::string& relative : files_in(dir)) {
    const fs::path path = dir / relative;
    const std::string name = path.filename().string();
    // A temporary file of a killed writer: never read by vssga, removed by the next run.
    if (name.size() > 1 && name.front() == '.' && name.find(".vssga-tmp-") != std::string::npos)
      continue;
    // A checkpoint belongs to the tune run whose config.toml is beside its case directory
    // (RUN/case1/checkpoint.vck; in a sweep, SWEEP/runs/ID/case1/checkpoint.vck).
    std::string hash;
    const fs::path config = path.parent_path().parent_path() / "config.toml";
    if (path.extension() == ".vck" && fs::exists(config)) {
      try {
        hash = app::config_hash(app::parse_tune_config(read_file(config), "config.toml"));
      } catch (const std::exception& e) {
        bad.push_back(fmt::format("{}: {}", fs::relative(config, dir).string(), e.what()));
        continue;
      }
    }
    if (const std::string why = check_file(path, hash); !why.empty()) {
      bad.push_back(fmt::format("{}: {}", relative, why));
    }
  }
  return bad;
}

std::string tiny_tune_config(int population, int generations, int seed) {
  return fmt::format(
      "[run]\ncases = [1]\nseed = {}\n\n[ga]\npopulation = {}\ngenerations = {}\nelites = 2\n\n"
      "[vss]\nwindow_generations = 2\nnarrowed_generations = 2\n\n"
      "[trajectory]\ntotal_time_s = 0.5\nramp_time_s = 0.125\n",
      seed, population, generations);
}

std::string slow_tune_config(int population, int generations) {
  return fmt::format(
      "[run]\ncases = [1]\nseed = 3\n[ga]\npopulation = {}\ngenerations = {}\nelites = 2\n"
      "[vss]\nwindow_generations = 2\nnarrowed_generations = 2\n"
      "[simulation]\nservo_period_s = 1e-4\nsubsteps = 4\n",
      population, generations);
}

}  // namespace vssga::test
