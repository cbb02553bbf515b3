#include "vssga/app/plot/tracking_report.hpp"

#include <fmt/format.h>

#include "vssga/app/plot/plots.hpp"
#include "vssga/core/atomic_file.hpp"

namespace vssga::app {

TrackingServo tracking_servo(const sim::SimulationConfig& config) {
  return {!config.servo.ideal(), config.servo.torque_limit_nm};
}

bool write_tracking_report(const std::filesystem::path& dir, const std::string& prefix,
                           const std::vector<sim::TraceSample>& samples, sim::PathPlane plane,
                           const std::string& title, const PlotOptions& plot_options,
                           const TrackingServo& servo) {
  std::string csv =
      "t_s,desired_x_m,desired_y_m,desired_z_m,actual_x_m,actual_y_m,actual_z_m,error_x_m,"
      "error_y_m,error_z_m,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,tau1,tau2,tau3,tau4,tau5,"
      "tau6";
  // The servo loop's columns are appended, so that the ideal loop's file stays as it was.
  if (servo.servo_columns) {
    for (const char* name : {"q_m", "qd_e", "tau_c"}) {
      for (int j = 1; j <= 6; ++j) csv += fmt::format(",{}{}", name, j);
    }
  }
  csv += '\n';
  for (const sim::TraceSample& s : samples) {
    const sim::Vector3 e = s.desired_m - s.actual_m;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}", s.t_s, s.desired_m.x(), s.desired_m.y(),
                       s.desired_m.z(), s.actual_m.x(), s.actual_m.y(), s.actual_m.z(), e.x(),
                       e.y(), e.z());
    for (const auto* v : {&s.q, &s.qd, &s.tau}) {
      for (int j = 0; j < 6; ++j) csv += fmt::format(",{}", (*v)[j]);
    }
    if (servo.servo_columns) {
      for (const auto* v : {&s.q_measured, &s.qd_estimated, &s.tau_commanded}) {
        for (int j = 0; j < 6; ++j) csv += fmt::format(",{}", (*v)[j]);
      }
    }
    csv += '\n';
  }
  const std::filesystem::path csv_path = dir / (prefix + "trajectory.csv");
  core::write_file_atomically(csv_path, csv);

  const int lateral_column = plane == sim::PathPlane::XZ ? 4 : 3;  // gnuplot columns are 1-based
  const char* lateral_name = plane == sim::PathPlane::XZ ? "z" : "y";
  // Relative to dir, gnuplot's working directory: no path of the user's enters the script.
  const std::string data = gnuplot_file(prefix + "trajectory.csv");
  const bool path_rendered = render_plot(
      dir, prefix + "path",
      fmt::format("set datafile separator ','\nset title {}\n"
                  "set xlabel 'x [m]'\nset ylabel '{} [m]'\nset grid\nset key top right\n"
                  "plot {} using 2:{} with lines lw 2 title 'desired', '' using 5:{} "
                  "with lines dt 2 lw 2 title 'actual'",
                  gnuplot_text(title + ": desired vs actual path"), lateral_name, data,
                  lateral_column, lateral_column + 3),
      plot_options);
  const bool error_rendered = render_plot(
      dir, prefix + "error",
      fmt::format("set datafile separator ','\nset title {}\n"
                  "set xlabel 't [s]'\nset ylabel '|e| [m]'\nset grid\nset format y '%g'\n"
                  "plot {} using 1:(sqrt($8**2+$9**2+$10**2)) with lines lw 2 "
                  "title '|p_r - p|'",
                  gnuplot_text(title + ": position error"), data),
      plot_options);
  // Torque panel: one panel a joint, the applied torque against time, and the limit (the loop's,
  // solid; the PUMA 560's maximum torques, dashed, where the loop sets none).
  std::string torque_plot = fmt::format(
      "set datafile separator ','\nset multiplot layout 3,2 title {}\nset grid\n"
      "set xlabel 't [s]'\nset format y '%g'\nunset key\n",
      gnuplot_text(title + ": applied joint torques"));
  for (int j = 0; j < 6; ++j) {
    const bool limited = servo.torque_limit_nm[j] != sim::ServoLoopConfig::kNoLimit;
    const double limit = limited ? servo.torque_limit_nm[j] : sim::kPuma560MaxTorqueNm[j];
    torque_plot += fmt::format(
        "set ylabel 'tau{} [N m]'\nplot {} using 1:{} with lines lw 1, {} with lines dt {} lc "
        "rgb 'red', {} with lines dt {} lc rgb 'red'\n",
        j + 1, data, 23 + j, limit, limited ? 1 : 2, -limit, limited ? 1 : 2);
  }
  torque_plot += "unset multiplot";
  const bool torque_rendered = render_plot(dir, prefix + "torque", torque_plot, plot_options);
  return path_rendered && error_rendered && torque_rendered;
}

}  // namespace vssga::app
