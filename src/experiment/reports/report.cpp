// Report plumbing: read an output folder, draw its figures and animations, write report.md.
#include "report.hpp"

#include "margins_report.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <thread>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "twip/errors.hpp"
#include "twip/experiment/run_plan.hpp"
#include "twip/input_file.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/viewer_report.hpp"
#include "twip/io/script_path.hpp"
#include "twip/sim/simulate.hpp"
#include "twip/types.hpp"

namespace twip::report {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const std::string& path) {
  const std::string text = read_input_file(path, kOutputFile);
  try {
    return nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw input_error(path, "json", "", std::string("malformed JSON: ") + e.what());
  }
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// True when a script's wait status (through sh) says it was stopped by
/// SIGINT or SIGTERM: killed by it, or sh's 128 + signal for a child killed by it.
bool stopped_by_signal(int status) {
  const int signal = WIFSIGNALED(status) ? WTERMSIG(status)
                     : WIFEXITED(status) && WEXITSTATUS(status) > 128 ? WEXITSTATUS(status) - 128
                                                                     : 0;
  return signal == SIGINT || signal == SIGTERM;
}

/// `sh -c command` in its own process group, waited for while `stop` is polled: on a stop
/// (SIGINT/SIGTERM to twip alone, as a scheduler sends it, or a terminal's Ctrl-C) the script's
/// group gets SIGTERM. (std::system ignored SIGINT in twip while the script ran, so a SIGINT
/// to twip alone waited for the script to end.) Returns the wait status, or -1 if it could
/// not start.
int run_shell(const std::string& command, const std::atomic<bool>* stop) {
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
  pid_t pid = 0;
  const int failed = posix_spawn(&pid, "/bin/sh", nullptr, &attributes, const_cast<char**>(argv), environ);
  posix_spawnattr_destroy(&attributes);
  if (failed) return -1;
  bool signalled = false;
  for (int status = 0;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) return status;
    if (done < 0 && errno != EINTR) return -1;
    if (stop && stop->load() && !signalled) {
      ::kill(-pid, SIGTERM);  // the whole group: sh and the script it runs
      signalled = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::vector<std::string> list_files(const std::string& dir, const std::string& extension,
                                    const std::string& prefix) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == extension)
      files.push_back(prefix + entry.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

/// The experiment's animations from the trajectories of the first sweep point.
std::vector<std::string> make_animations(const Inputs& in, const std::string& out_dir,
                                         std::ostream& log, const std::atomic<bool>* stop) {
  std::vector<std::string> written;
  for (const AnimationEntry& a : in.record.animations) {
    std::vector<std::string> files, labels;
    for (const std::string& model : a.models)
      for (const RunRecord& r : in.runs)
        if (r.point == 0 && r.model == model && r.controller == a.controller &&
            r.scenario == a.scenario && !r.trajectory.empty()) {
          files.push_back(out_dir + "/" + r.trajectory);
          labels.push_back(model);
        }
    const std::string& file = a.file;
    if (files.empty()) {
      log << "twip: warning: no trajectory for animation " << file << "\n";
      continue;
    }
    std::string command = "/usr/bin/python3 ";
    command += quoted(script_path("animate.py"));
    command += " -o ";
    // The one output-path check, as for every writer: a FIFO or device node named like the
    // animation is refused (InputError), never replaced by the script's rename.
    command += quoted(check_output_path((fs::path(out_dir) / file).string()));
    command += " --max-frames 300 --labels ";
    for (size_t i = 0; i < labels.size(); ++i) command += (i ? "," : "") + labels[i];
    command += " --";
    for (const auto& f : files) command += " " + quoted(f);
    log << "twip: animating " << file << "\n";
    if (run_script(command, out_dir + "/animations.log", log, stop)) written.push_back(file);
  }
  return written;
}

}  // namespace

std::string num(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}
std::string opt(const std::optional<double>& v, int digits) {
  return v ? num(*v, digits) : "never";
}

std::string table_cell(const std::string& text) {
  std::string cell;
  for (char c : text) cell += c == '|' ? std::string("\\|") : std::string(1, c);
  return cell;
}

RunMetrics shown_metrics(const RunRecord& run) { return run.metrics.value_or(RunMetrics{}); }

Inputs read_inputs(const std::string& out_dir) {
  Inputs in;
  in.record = read_experiment_record(read_json(out_dir + "/experiment.json"), out_dir + "/experiment.json");
  in.linearization_record = read_linearizations_record(read_json(out_dir + "/linearizations.json"),
                                                       out_dir + "/linearizations.json");
  in.runs = read_run_records(out_dir + "/runs.csv", &in.layout);
  std::error_code ec;
  if (fs::exists(out_dir + "/bisection.csv", ec)) in.bisection = read_bisection_records(out_dir + "/bisection.csv");
  if (fs::exists(out_dir + "/pole_splits.csv", ec))
    in.splits = read_pole_split_records(out_dir + "/pole_splits.csv");
  const std::string roa = out_dir + "/" + kRoaFile, robustness = out_dir + "/" + kRobustnessFile;
  if (fs::exists(roa, ec)) in.roa = read_roa_record(read_json(roa), roa);
  if (fs::exists(robustness, ec)) in.robustness = read_robustness_record(read_json(robustness), robustness);
  return in;
}

namespace {

/// The units of the swept and bisected parameters, for the plot script's axis labels.
nlohmann::json axes_json(const Inputs& in) {
  nlohmann::json units = nlohmann::json::object();
  for (const std::string& param : in.record.sweep_params) units[param] = parameter_unit(param);
  for (const BisectionEntry& search : in.record.bisections)
    units[search.param] = parameter_unit(search.param);
  return {{"units", units}};
}

/// figures.json's "skipped" entries as "file: reason"; none when the script did not write it
/// (plotting failed: figures.log says why, and the Figures section says so).
std::vector<std::string> skipped_figures(const std::string& figures_json) {
  std::error_code ec;
  if (!fs::exists(figures_json, ec)) return {};
  std::vector<std::string> out;
  for (const auto& s : read_json(figures_json).value("skipped", nlohmann::json::array()))
    out.push_back(s.value("file", "?") + ": " + s.value("reason", ""));
  return out;
}

/// The viewers and their section, or (optional output, as the figures: a full disk costs
/// the viewers, not the report) a section saying why there are none.
std::string views_or_why_not(const Inputs& in, const std::string& out_dir, std::ostream& log) {
  try {
    return write_views(in, out_dir, log);
  } catch (const InputError& e) {
    log << "twip: warning: trajectory viewers not written: " << e.what() << "\n";
    return std::string("## Trajectory viewers\n\nNot written: ") + e.what() + "\n\n";
  }
}

}  // namespace

/// A script stopped by SIGINT/SIGTERM, or the stop flag, throws Interrupted, never a report
/// that silently lacks figures.
bool run_script(const std::string& command, const std::string& log_file, std::ostream& log,
                const std::atomic<bool>* stop) {
  const auto interrupted = [&] {
    return Interrupted("the report was interrupted at " + command.substr(0, 60) + "...");
  };
  if (stop && stop->load()) throw interrupted();
  const int status = run_shell(command + " > " + quoted(log_file) + " 2>&1", stop);
  if (stopped_by_signal(status) || (stop && stop->load())) throw interrupted();
  if (status == 0) return true;
  log << "twip: warning: " << command.substr(0, 60) << "... failed, see " << log_file << "\n";
  return false;
}

bool run_python_script(const std::string& name, const std::vector<std::string>& args,
                       const std::string& log_file, std::ostream& log,
                       const std::atomic<bool>* stop) {
  std::string command = "/usr/bin/python3 " + quoted(script_path(name));
  for (const std::string& a : args) command += " " + quoted(a);
  return run_script(command, log_file, log, stop);
}

void write_report(const std::string& out_dir, std::ostream& log, const std::atomic<bool>* stop) {
  Inputs in = read_inputs(out_dir);
  ensure_directory(out_dir + "/figures");
  write_file_atomically(out_dir + "/figures/axes.json", axes_json(in).dump(1) + "\n");
  run_python_script("plot_results.py", {out_dir}, out_dir + "/figures.log", log, stop);
  write_margin_data(in, out_dir, log);  // loop analysis: margins/*.csv => figures/margins_*.png
  run_python_script("plot_margins.py", {out_dir}, out_dir + "/margins.log", log, stop);
  if (in.roa || in.robustness)  // the slices and parameter boxes => figures/roa_*, robustness_*
    run_python_script("plot_figure.py", {"--study", out_dir}, out_dir + "/analysis_figures.log", log, stop);
  in.figures = list_files(out_dir + "/figures", ".png", "figures/");
  in.skipped_figures = skipped_figures(out_dir + "/figures/figures.json");
  in.animations = make_animations(in, out_dir, log, stop);
  const std::string markdown = (in.record.report == "paper" ? paper_report_markdown(in)
                                                              : study_report_markdown(in)) +
                               views_or_why_not(in, out_dir, log);
  write_file_atomically(out_dir + "/report.md", markdown);
  log << "twip: wrote " << out_dir << "/report.md (" << in.runs.size() << " runs)\n";
  // The same text rendered in the browser (docs/viewer.md): one source, never two contents.
  // Optional output, as the figures: a full disk costs the rendering, not the report.
  try {
    write_file_atomically(out_dir + "/report.html", report_html(markdown, in.record.name + ": report"));
  } catch (const InputError& e) {
    log << "twip: warning: report.html not written: " << e.what() << "\n";
    std::error_code ec;
    fs::remove(out_dir + "/report.html", ec);  // never an older report beside the new report.md
  }
}

std::string linearizations_section(const Inputs& in) {
  std::ostringstream o;
  o << "## Linearizations at upright rest (nominal robot)\n\nx' = A x + B u, x = [s, v, pitch, "
       "pitch_rate, heading, heading_rate], u = [V_R, V_L] (CONVENTIONS).\n\n";
  auto table = [&o](const Matrix& m, const std::vector<std::string>& cols) {
    o << "| |";
    for (const auto& c : cols) o << " " << c << " |";
    o << "\n|---|";
    for (size_t i = 0; i < cols.size(); ++i) o << "---|";
    o << "\n";
    for (size_t i = 0; i < m.size(); ++i) {
      o << "| " << state_names()[i] << " |";
      for (double v : m[i]) o << " " << num(v, 5) << " |";
      o << "\n";
    }
  };
  for (const ModelLinearization& lin : in.linearization_record.models) {
    o << "### " << lin.model << "\n\nA:\n\n";
    table(lin.A, {state_names().begin(), state_names().end()});
    o << "\nB:\n\n";
    table(lin.B, {input_names().begin(), input_names().end()});
    o << "\n";
  }
  return o.str();
}

std::string gains_section(const Inputs& in) {
  std::ostringstream o;
  o << "## Gains and closed-loop poles\n\nK (u = -K y; rows V_R, V_L) of each controller as run "
       "on each model; poles are eig(A - B K) of the run model's linearization (nominal "
       "robot).\n\n";
  for (const DesignEntry& d : in.linearization_record.designs) {
    bool zero = true;
    for (const auto& row : d.K)
      for (double v : row) zero = zero && v == 0.0;
    if (zero) continue;
    o << "**" << d.controller << " on " << d.model << "** (designed on " << d.design_model
      << "):\n\n```\n";
    for (size_t i = 0; i < 2 && i < d.K.size(); ++i) {
      o << (i ? "V_L:" : "V_R:");
      for (double v : d.K[i]) o << " " << num(v, 6);
      o << "\n";
    }
    o << "poles:";
    for (const auto& p : d.closed_loop_poles) {
      const double re = p[0], im = p[1];
      o << " " << num(re, 4);
      if (std::abs(im) > 1e-9) o << (im > 0 ? "+" : "") << num(im, 4) << "i";
    }
    o << "\n```\n\n";
  }
  return o.str();
}

std::string figures_section(const Inputs& in) {
  std::ostringstream o;
  o << "## Figures\n\n";
  if (in.figures.empty()) o << "No figures (plotting failed or nothing to plot; see figures.log).\n\n";
  for (const auto& f : in.figures) o << "![" << f << "](" << f << ")\n\n";
  for (const auto& a : in.animations) o << "Animation: [" << a << "](" << a << ")\n\n";
  if (!in.skipped_figures.empty()) {
    o << "Not drawn:\n\n";
    for (const auto& s : in.skipped_figures) o << "- " << s << "\n";
    o << "\n";
  }
  return o.str();
}

/// "payload.mass = 0.5 kg, scenario.x0.pitch = 0.2 rad" (empty without sweeps).
std::string sweep_label(const RecordLayout& layout, const std::vector<double>& values) {
  std::string label;
  for (size_t a = 0; a < layout.sweep_params.size() && a < values.size(); ++a) {
    const std::string unit = parameter_unit(layout.sweep_params[a]);
    label += (a ? ", " : "") + layout.sweep_params[a] + " = " + format_number(values[a]) +
             (unit.empty() ? "" : " " + unit);
  }
  return label;
}

std::optional<double> supply_load(const RunRecord& run) {
  if (!run.metrics) return std::nullopt;
  if (run.metrics->supply_demand_ratio) return run.metrics->supply_demand_ratio;
  return run.metrics->peak_abs_voltage_V / kDefaultSupply_V;
}

bool over_supply(const RunRecord& run) {
  const std::optional<double> load = supply_load(run);
  return load && *load > 1.0;
}

namespace {

/// "- run 12 (full / lqr / tilt, sweep point): demand 3.2 x the supply" (or "x 24 V").
std::string supply_line(const Inputs& in, const RunRecord& r) {
  const bool own = r.metrics->supply_demand_ratio.has_value();
  return "- run " + std::to_string(r.run) + " (" + r.model + " / " + r.controller + " / " +
         r.scenario + (r.sweep_values.empty() ? "" : ", " + sweep_label(in.layout, r.sweep_values)) +
         "): " + to_string(r.status) + (r.recovered ? ", recovered" : "") + ", " +
         (own ? "demand " + num(*supply_load(r)) + " x the supply"
              : "peak " + num(r.metrics->peak_abs_voltage_V, 4) + " V = " +
                    num(*supply_load(r)) + " x " + num(kDefaultSupply_V) + " V") +
         "\n";
}

}  // namespace

std::string supply_section(const Inputs& in) {
  std::string list;
  long own = 0, defaulted = 0, over = 0, over_recovered = 0;
  double worst = 0.0;
  for (const RunRecord& r : in.runs) {
    if (!supply_load(r)) continue;
    ++(r.metrics->supply_demand_ratio ? own : defaulted);
    worst = std::max(worst, *supply_load(r));
    if (!over_supply(r)) continue;
    over_recovered += r.recovered;
    if (over++ < 25) list += supply_line(in, r);
  }
  std::ostringstream o;
  o << "## Supply voltage\n\n";
  if (own > 0)
    o << own << " runs checked against the robot's `motor_supply_voltage` (runs.csv "
         "`supply_demand_ratio`: peak unsaturated demand / supply, offset included). ";
  if (defaulted > 0)
    o << defaulted << " runs" << (own > 0 ? " whose robot gives" : "' robot gives")
      << " no `motor_supply_voltage`, checked against a default " << num(kDefaultSupply_V)
      << " V (runs.csv `peak_abs_voltage_V`, the peak applied |V|: a lower bound of the "
         "demand). ";
  if (own + defaulted == 0) return o.str() + "No run has metrics.\n\n";
  o << "Largest demand " << num(worst) << " x the supply. ";
  if (over == 0) return o.str() + "No run demanded more than the supply.\n\n";
  o << "**" << over << " runs demanded more than the supply, " << over_recovered
    << " of them counted as recovered** (a real robot would saturate there; a controller's "
       "`saturation` models that; runs.csv keeps their status)"
    << (over > 25 ? ", the first 25 listed" : "") << ":\n\n" << list;
  return o.str() + "\n";
}

}  // namespace twip::report
