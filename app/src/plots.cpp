#include "plots.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <system_error>

namespace vssga::app {

std::string gnuplot_quote(const std::filesystem::path& path) {
  std::string out = "'";
  for (const char c : path.string()) {
    if (c == '\'') out += "''";  // gnuplot doubles a quote inside single quotes
    else out += c;
  }
  return out + "'";
}

bool render_plot(const std::filesystem::path& dir, const std::string& name,
                 const std::string& plot_commands) {
  struct Format {
    const char* extension;
    const char* terminal;
  };
  const Format formats[] = {{"png", "pngcairo size 960,640 noenhanced"},
                            {"svg", "svg size 960,640 dynamic noenhanced"}};
  for (const Format& format : formats) {
    const std::filesystem::path target = dir / fmt::format("{}.{}", name, format.extension);
    const std::filesystem::path temporary =
        dir / fmt::format(".{}.{}.tmp-{}", name, format.extension, ::getpid());
    const std::string script =
        fmt::format("set terminal {}\nset output {}\n{}\nunset output\n", format.terminal,
                    gnuplot_quote(temporary), plot_commands);
    FILE* pipe = ::popen("gnuplot 2>&1", "w");
    bool ok = pipe != nullptr;
    if (ok) {
      ok = std::fwrite(script.data(), 1, script.size(), pipe) == script.size();
      ok = (::pclose(pipe) == 0) && ok;
    }
    std::error_code ec;
    if (ok && std::filesystem::exists(temporary, ec)) {
      std::filesystem::rename(temporary, target, ec);
      ok = !ec;
    } else {
      ok = false;
    }
    if (!ok) {
      std::filesystem::remove(temporary, ec);
      spdlog::warn("plot {} not rendered (is gnuplot installed? scripts/bootstrap.sh installs it)",
                   target.string());
      return false;
    }
  }
  return true;
}

}  // namespace vssga::app
