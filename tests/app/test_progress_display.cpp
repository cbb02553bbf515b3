// The status line of vssga tune: rewritten in place on a terminal, silent when quiet.
#include <doctest/doctest.h>

#include <cstdio>
#include <string>

#include "vssga/app/tune/progress_display.hpp"

using vssga::app::ProgressDisplay;
using vssga::app::ProgressSample;

namespace {

std::string contents(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) text += static_cast<char>(c);
  return text;
}

ProgressSample sample(int generation) {
  ProgressSample s;
  s.case_number = 2;
  s.generation = generation;
  s.generations = 200;
  s.best_ev = 0.25;
  s.evaluations_per_s = 123.4;
  s.case_eta_s = 75;
  s.job_eta_s = 200;
  return s;
}

}  // namespace

TEST_CASE("progress display: the status line names case, generation, Ev, VSS state, rate, ETAs") {
  CHECK(ProgressDisplay::status_text(sample(7)) ==
        "case 2 | gen    7/200 | best Ev 0.250000 | normal   |   123.4 eval/s | ETA 1m15s (job "
        "3m20s)");
  ProgressSample outside = sample(7);
  outside.job_eta_s = outside.case_eta_s;  // the last case: no job ETA beside it
  outside.gains_outside = 3;
  CHECK(ProgressDisplay::status_text(outside) ==
        "case 2 | gen    7/200 | best Ev 0.250000 | normal   |   123.4 eval/s | ETA 1m15s | 3 "
        "gains outside the original space");
}

TEST_CASE(
    "progress display: live mode rewrites one line in place and ends it with the final line") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  {
    ProgressDisplay display(file, ProgressDisplay::Mode::Live);
    display.update(sample(1));
    display.update(sample(2));
    display.finish_case("case 2: best Ev 0.25");
  }
  CHECK(contents(file) == "\r\x1b[K" + ProgressDisplay::status_text(sample(1)) + "\r\x1b[K" +
                              ProgressDisplay::status_text(sample(2)) +
                              "\r\x1b[Kcase 2: best Ev 0.25\n");
  std::fclose(file);
}

TEST_CASE("progress display: an open live line is ended before the display goes; quiet is silent") {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  { ProgressDisplay(file, ProgressDisplay::Mode::Live).update(sample(1)); }
  CHECK(contents(file).back() == '\n');
  std::FILE* quiet_file = std::tmpfile();
  REQUIRE(quiet_file != nullptr);
  {
    ProgressDisplay quiet(quiet_file, true);
    CHECK(quiet.mode() == ProgressDisplay::Mode::Silent);
    quiet.update(sample(1));
    quiet.finish_case("done");
  }
  CHECK(contents(quiet_file).empty());
  std::fclose(file);
  std::fclose(quiet_file);
}
