#include <legbench/bench/report/plant_report.h>

#include <legbench/bench/report/gnuplot.h>

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <spdlog/fmt/fmt.h>

namespace legbench::bench {

namespace {

namespace fs = std::filesystem;

constexpr double kRadpsToRpm = 60.0 / (2.0 * std::numbers::pi);

std::string io_error(const std::string& what, const fs::path& path) {
  return what + " " + path.string() + ": " + std::strerror(errno);
}

// Renames tmp over path; on failure removes tmp and throws.
void commit(const fs::path& tmp, const fs::path& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string() + ": " + ec.message());
  }
}

std::string linkage_text(const plant::LinkageParameters& l) {
  if (l.type == plant::LinkageType::ball_screw_lever) {
    return fmt::format("ball screw {:g} mm lead + lever {:g} mm (N {:.4g}, eta {:g})", l.lead_m * 1e3,
                       l.lever_arm_m * 1e3, plant::linkage_ratio(l), l.efficiency);
  }
  return fmt::format("gear stage {:g}:1 (eta {:g})", l.ratio, l.efficiency);
}

std::string ok(bool pass) { return pass ? "ok" : "FAIL"; }

}  // namespace

fs::path temporary_sibling(const fs::path& path) {
  fs::path tmp = path;
  tmp += fmt::format(".tmp-{}", static_cast<long>(::getpid()));
  return tmp;
}

void write_plant_csv(const fs::path& path, const std::vector<PlantSample>& samples) {
  const fs::path tmp = temporary_sibling(path);
  errno = 0;
  std::FILE* out = std::fopen(tmp.c_str(), "w");
  if (!out) throw std::runtime_error(io_error("cannot open", tmp));
  std::fputs(kPlantCsvHeader, out);
  std::fputc('\n', out);
  auto put3 = [out](const Eigen::Vector3d& v) { std::fprintf(out, ",%.17g,%.17g,%.17g", v[0], v[1], v[2]); };
  for (const PlantSample& s : samples) {
    std::fprintf(out, "%.17g", s.t_s);
    put3(s.q);
    put3(s.qd);
    put3(s.qdd);
    put3(s.tau_ne);
    put3(s.tau_le);
    put3(s.tau_sb);
    put3(s.toe_frame0_m);
    std::fputc('\n', out);
  }
  const bool failed = std::ferror(out) != 0;
  if (std::fclose(out) != 0 || failed) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error(io_error("cannot write", tmp));
  }
  commit(tmp, path);
}

std::string format_plant_summary(const config::Scenario& scenario, const PlantSummary& summary,
                                 const plant::DriveSet& drives, const std::string& drive_source) {
  std::string out;
  auto line = [&out](const std::string& text) {
    out += text;
    out += '\n';
  };
  const std::size_t count = scenario.sample_count();
  line(fmt::format("Scenario {} ({}): {} cycle{} of {:g} s, {} samples every {:g} s, t = 0 .. {:g} s", scenario.name,
                   scenario.source, scenario.cycles, scenario.cycles == 1 ? "" : "s", scenario.cycle_s, count,
                   scenario.sample_period_s, scenario.sample_time(count - 1)));
  std::string hip = "fixed socket, thigh vertical";
  if (scenario.hip) {
    hip = scenario.hip->mode == config::HipMode::prescribed
              ? "prescribed"
              : fmt::format("loaded ({:g} kg; prescribed with y_m nominal for inverse dynamics)",
                            scenario.hip->load_mass_kg);
  }
  line(fmt::format("Hip: {}. Ground contact: {}. Reflected drive inertia: {}.", hip,
                   scenario.contact ? "defined, not used (inverse dynamics of the free leg)" : "none",
                   scenario.reflected_inertia ? "on" : "off"));
  line("");
  line("Joint demands (Newton-Euler inverse dynamics)");
  line(fmt::format("  {:<10} {:>14} {:>14} {:>14} {:>16}", "joint", "peak|tau| N m", "RMS tau N m", "peak|qd| rad/s",
                   "peak|tau*qd| W"));
  for (int j = 0; j < plant::kJointCount; ++j) {
    const JointStats& s = summary.joints[j];
    line(fmt::format("  {:<10} {:>14.6g} {:>14.6g} {:>14.6g} {:>16.6g}", plant::kJointNames[j], s.peak_abs_torque_Nm,
                     s.rms_torque_Nm, s.peak_abs_speed_radps, s.peak_abs_power_W));
  }
  line("");
  const MethodDisagreement& d = summary.disagreement;
  line(fmt::format("Largest disagreement between methods: {:.3g} N m ({} at t = {:g} s); NE-LE {:.3g}, "
                   "NE-Simbody {:.3g}, LE-Simbody {:.3g} N m",
                   d.max_abs_Nm, plant::kJointNames[d.joint], d.t_s, d.ne_le_Nm, d.ne_sb_Nm, d.le_sb_Nm));
  line("");
  line(fmt::format("Drives from {} (verify the values it marks 'recalled' against the data sheets)", drive_source));
  line("  motor torque = joint torque / (N eta) when the motor drives, x eta / N when the joint back-drives it");
  for (int j = 0; j < plant::kJointCount; ++j) {
    const plant::DriveParameters& drive = drives[j];
    line(fmt::format("  {:<9} {} + {} + {}", drive.joint, drive.motor.name, drive.gearhead.name,
                     linkage_text(drive.linkage)));
  }
  auto row = [&](const std::string& label, auto&& cell) {
    std::string text = fmt::format("  {:<34}", label);
    for (int j = 0; j < plant::kJointCount; ++j) text += fmt::format(" {:>16}", cell(j));
    line(text);
  };
  const auto& c = summary.drives;
  row("", [&](int j) { return std::string(plant::kJointNames[j]); });
  row("total ratio N, efficiency eta", [&](int j) { return fmt::format("{:.5g}, {:.3g}", c[j].ratio, c[j].efficiency); });
  row("RMS motor torque (N m)", [&](int j) { return fmt::format("{:.4g} {}", c[j].rms_motor_torque_Nm, ok(c[j].continuous_ok)); });
  row("  vs nominal torque (N m)", [&](int j) { return fmt::format("{:.4g}", drives[j].motor.nominal_torque_Nm); });
  row("peak motor torque (N m)", [&](int j) { return fmt::format("{:.4g} {}", c[j].peak_motor_torque_Nm, ok(c[j].peak_ok)); });
  row("  vs stall torque (N m)", [&](int j) { return fmt::format("{:.4g}", drives[j].motor.stall_torque_Nm); });
  row("peak motor speed (rpm)",
      [&](int j) { return fmt::format("{:.5g} {}", c[j].peak_motor_speed_radps * kRadpsToRpm, ok(c[j].speed_ok)); });
  row("  vs max speed (rpm)", [&](int j) { return fmt::format("{:.5g}", c[j].speed_limit_radps * kRadpsToRpm); });
  row("RMS / peak gearhead torque (N m)", [&](int j) {
    return fmt::format("{:.3g}/{:.3g} {}", c[j].rms_gearhead_torque_Nm, c[j].peak_gearhead_torque_Nm, ok(c[j].gearhead_ok));
  });
  row("  vs continuous / intermittent", [&](int j) {
    return fmt::format("{:.3g}/{:.3g}", drives[j].gearhead.max_continuous_torque_Nm,
                       drives[j].gearhead.max_intermittent_torque_Nm);
  });
  row("peak voltage needed (V, info)", [&](int j) {
    return fmt::format("{:.3g} of {:g}", c[j].peak_voltage_V, drives[j].motor.nominal_voltage_V);
  });
  row("verdict", [&](int j) { return std::string(c[j].pass() ? "PASS" : "FAIL"); });
  line("");
  line(fmt::format("  (max speed = the lower of the motor's max. permissible speed and the gearhead's max. input "
                   "speed; RMS over t = 0 .. {:g} s)",
                   scenario.sample_time(count - 1)));
  std::string verdict = summary.all_drives_pass() ? "Motor selection: PASS (every drive within its motor and gearhead ratings)"
                                                  : "Motor selection: FAIL (";
  if (!summary.all_drives_pass()) {
    bool first = true;
    for (int j = 0; j < plant::kJointCount; ++j) {
      if (c[j].pass()) continue;
      verdict += (first ? "" : "; ") + std::string(plant::kJointNames[j]) + ":";
      if (!c[j].continuous_ok) verdict += " RMS torque above nominal";
      if (!c[j].peak_ok) verdict += " peak torque above stall";
      if (!c[j].speed_ok) verdict += " speed above max";
      if (!c[j].gearhead_ok) verdict += " gearhead torque above rating";
      first = false;
    }
    verdict += ")";
  }
  line(verdict);
  return out;
}

std::string plant_plot_script(const fs::path& csv, const fs::path& png, const std::string& title) {
  std::string s;
  auto add = [&s](const std::string& text) {
    s += text;
    s += '\n';
  };
  add("set datafile separator ','");
  add("set datafile columnheaders");
  add(gnuplot_png_terminal(1500, 1900, 10));
  add("set output " + gnuplot_quote_path(png));
  add("data = " + gnuplot_quote_path(csv));
  add("set multiplot title " + gnuplot_quote(title) + " font ',14' noenhanced");
  add("set grid");
  add("set key top right font ',8'");
  add("set lmargin 11");
  // Columns: 1 t; q 2-4; qd 5-7; qdd 8-10; tau_ne 11-13; tau_le 14-16; tau_sb 17-19; toe 20-22.
  const char* names[] = {"knee", "ankle pf", "ankle ie"};
  const double width = 1.0 / 3.0;
  const double top = 0.965;  // below the title
  const double joint_height = 0.19;
  struct Row {
    const char* label;
    int first_column;
    double scale;
  };
  const Row rows[] = {{"angle (deg)", 2, 180.0 / std::numbers::pi},
                      {"velocity (rad/s)", 5, 1.0},
                      {"acceleration (rad/s^2)", 8, 1.0}};
  for (int r = 0; r < 4; ++r) {
    for (int j = 0; j < 3; ++j) {
      add(fmt::format("set origin {:.4f},{:.4f}", j * width, top - (r + 1) * joint_height));
      add(fmt::format("set size {:.4f},{:.4f}", width, joint_height));
      add("set xlabel 't (s)'");
      if (r < 3) {
        const Row& row = rows[r];
        add(fmt::format("set ylabel '{} {}'", names[j], row.label));
        add(fmt::format("plot data using 1:(column({})*{:.17g}) with lines lw 2 lc rgb '#1f77b4' notitle",
                        row.first_column + j, row.scale));
      } else {
        add(fmt::format("set ylabel '{} torque (N m)'", names[j]));
        add(fmt::format("plot data using 1:{} with lines lw 4 lc rgb '#1f77b4' title 'Newton-Euler', "
                        "data using 1:{} with lines lw 2 dt 2 lc rgb '#d62728' title 'Lagrange-Euler', "
                        "data using 1:{} with lines lw 1.5 dt 3 lc rgb '#2ca02c' title 'Simbody'",
                        11 + j, 14 + j, 17 + j));
      }
    }
  }
  // Toe path in the sagittal plane of frame 0: x0 distal (drawn downward), y0 posterior (drawn leftward),
  // so the picture shows the leg as seen from its right side, walking to the right.
  const double toe_height = top - 4 * joint_height - 0.005;
  add(fmt::format("set origin {:.4f},0", 0.2));
  add(fmt::format("set size {:.4f},{:.4f}", 0.6, toe_height));
  add("set size ratio -1");
  add("set xrange [*:*] reverse");
  add("set yrange [*:*] reverse");
  add("set xlabel 'toe y_0 (m): posterior +, anterior to the right'");
  add("set ylabel 'toe x_0 (m): distal +, drawn down'");
  add("set title 'toe path in frame 0 (sagittal plane)'");
  add("plot data using 21:20 with lines lw 2 lc rgb '#9467bd' notitle, "
      "data every ::0::0 using 21:20 with points pt 7 ps 1.5 lc rgb '#9467bd' title 'start'");
  add("unset multiplot");
  add("set output");
  return s;
}

void write_plant_plot(const fs::path& gnuplot, const fs::path& csv, const fs::path& png, const std::string& title) {
  fs::path tmp = temporary_sibling(png);
  tmp += ".png";  // some terminals care about the extension
  const std::string script = plant_plot_script(csv, tmp, title);
  std::string failure;
  try {
    run_gnuplot(gnuplot, script);
  } catch (const std::runtime_error& error) {
    failure = error.what();
  }
  std::error_code ec;
  if (!failure.empty() || !fs::is_regular_file(tmp, ec) || fs::file_size(tmp, ec) == 0) {
    fs::remove(tmp, ec);
    throw std::runtime_error((failure.empty() ? std::string("gnuplot drew nothing") : failure) + " drawing " + png.string());
  }
  commit(tmp, png);
}

}  // namespace legbench::bench
