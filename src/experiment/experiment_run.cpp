// Runs an experiment (data flow):
//   (experiment)                 => designs: nominal linearizations, gains     [main thread]
//   (designs, plan, shard)       => rows of runs.csv, bisection.csv            [worker threads]
//   (pole_split_study)           => pole_splits.csv                            [main thread]
//   (output folder)              => figures, animations, report.md             (report.hpp)
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "report.hpp"
#include "run_worker.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/input_file.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/results.hpp"
#include "twip/io/table.hpp"
#include "twip/sim/metrics.hpp"

namespace twip {
namespace {

using Clock = std::chrono::steady_clock;
using Rows = std::vector<std::vector<std::string>>;

/// "runs 120/1000 (12%), 3 not ok, 4.1 s, ETA 30 s" at most every two seconds, and at the end.
class Progress {
 public:
  Progress(std::ostream& log, std::string what, long total, bool enabled)
      : log_(log), what_(std::move(what)), total_(total), enabled_(enabled) {}
  void add(long done_units, long failures) {
    done_ += done_units;
    failures_ += failures;
    const auto now = Clock::now();
    if (!enabled_ || (done_ < total_ && now - last_ < std::chrono::seconds(2))) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    char line[160];
    std::snprintf(line, sizeof line, "twip: %s %ld/%ld (%.0f%%), %ld not ok, %.1f s", what_.c_str(),
                  done_, total_, 100.0 * done_ / std::max(1L, total_), failures_, elapsed);
    log_ << line;
    if (done_ < total_ && done_ > 0)
      log_ << ", ETA " << std::lround(elapsed / done_ * (total_ - done_)) << " s";
    log_ << "\n" << std::flush;
  }
  long failures() const { return failures_; }

 private:
  std::ostream& log_;
  std::string what_;
  long total_, done_ = 0, failures_ = 0;
  bool enabled_;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

/// Runs units 0..count-1 on `jobs` threads and hands their rows to `sink` in unit order, so
/// the output is the same for any number of threads. Workers stay at most `window` units
/// ahead of the sink: memory is bounded whatever the number of units. When the context's
/// stop flag is set, no unit starts and running ones end (Interrupted); the units finished so
/// far still reach the sink, in order. Returns false when interrupted. An exception from a
/// unit other than Interrupted (a trajectory file that cannot be written, bad_alloc) or from
/// the sink stops every worker and is rethrown here once they have joined: an exception must
/// never leave a std::thread (std::terminate: no message, temporary files left behind).
bool run_units(const RunContext& context, long count, int jobs,
               const std::function<Rows(Worker&, long)>& unit,
               const std::function<void(const Rows&)>& sink) {
  const long window = 32L * jobs;
  auto stopped = [&] { return context.stop && context.stop->load(); };
  std::mutex mutex;
  std::condition_variable changed;
  std::map<long, Rows> done;
  long next = 0, written = 0;
  int running = jobs;
  std::exception_ptr failure;  // the first one, from a worker or the sink; guarded by mutex
  auto fail = [&](std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!failure) failure = std::move(e);
    changed.notify_all();
  };
  auto work = [&]() {
    try {
      Worker worker(context);
      for (;;) {
        long k;
        {
          std::unique_lock<std::mutex> lock(mutex);
          changed.wait(lock, [&] {
            return next >= count || next < written + window || stopped() || failure;
          });
          if (next >= count || stopped() || failure) break;
          k = next++;
        }
        Rows rows = unit(worker, k);
        std::lock_guard<std::mutex> lock(mutex);
        done.emplace(k, std::move(rows));
        changed.notify_all();
      }
    } catch (const Interrupted&) {
    } catch (...) {
      fail(std::current_exception());
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    changed.notify_all();
  };
  std::vector<std::thread> threads;
  threads.reserve(jobs);
  for (int i = 0; i < jobs; ++i) threads.emplace_back(work);
  auto deliver = [&](const Rows& rows) {
    try {
      sink(rows);
    } catch (...) {
      fail(std::current_exception());
    }
  };
  while (written < count) {
    Rows rows;
    {
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return done.count(written) > 0 || running == 0 || failure; });
      if (failure || !done.count(written)) break;  // failed, or interrupted before this unit
      rows = std::move(done[written]);
      done.erase(written);
    }
    deliver(rows);
    std::lock_guard<std::mutex> lock(mutex);
    ++written;
    changed.notify_all();
  }
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  const bool complete = written == count;
  for (const auto& [k, rows] : done) deliver(rows);  // finished after the gap, still in order
  if (failure) std::rethrow_exception(failure);
  return complete;
}

/// Rows of an earlier (interrupted) run of the same experiment, for --resume.
struct Previous {
  std::map<long, Rows> groups;  ///< complete groups of runs.csv
  std::map<std::pair<long, std::string>, std::vector<std::string>> bisections;  ///< (group, model)
  bool splits = false;
};

Previous read_previous(const std::string& out_dir, const std::string& experiment_json,
                       const RunContext& context) {
  Previous p;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(out_dir + "/experiment.json", ec)) return p;
  if (read_input_file(out_dir + "/experiment.json", kOutputFile) != experiment_json)
    throw input_error(out_dir + "/experiment.json", "--resume", out_dir,
                      "the folder holds another experiment (or other --set values); run "
                      "without --resume to replace it");
  if (fs::exists(out_dir + "/runs.csv", ec)) {
    const Table t = read_csv_file(out_dir + "/runs.csv");
    if (t.header != runs_header(context))
      throw input_error(out_dir + "/runs.csv", "header", "", "not the columns of this experiment");
    for (const auto& row : t.rows)
      p.groups[whole_number_cell(row[t.column("group")], out_dir + "/runs.csv", "group")].push_back(row);
    for (auto it = p.groups.begin(); it != p.groups.end();)
      it = static_cast<int>(it->second.size()) == context.plan->models() ? std::next(it)
                                                                         : p.groups.erase(it);
  }
  if (fs::exists(out_dir + "/bisection.csv", ec)) {
    const Table t = read_csv_file(out_dir + "/bisection.csv");
    if (t.header != bisection_header(context))
      throw input_error(out_dir + "/bisection.csv", "header", "", "not the columns of this experiment");
    for (const auto& row : t.rows)
      p.bisections[{whole_number_cell(row[t.column("group")], out_dir + "/bisection.csv", "group"),
                    row[t.column("model")]}] = row;
  }
  p.splits = fs::exists(out_dir + "/pole_splits.csv", ec);
  return p;
}

nlohmann::json poles_json(const Eigen::VectorXcd& poles) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < poles.size(); ++i) j.push_back({poles[i].real(), poles[i].imag()});
  return j;
}

std::string join(const std::vector<double>& values) {
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) s += (i ? " " : "") + format_number(values[i]);
  return s;
}

/// pp with every 4 + 2 split of the six split poles, on every model (nominal robot).
Table pole_split_table(const Experiment& e, const RunContext& context, std::ostream& log) {
  Table t;
  t.header = {"model", "heading_poles", "balance_poles", "status", "reason"};
  for (const MetricColumn& m : metric_columns()) t.header.emplace_back(m.name);
  Eigen::VectorXcd six(6);
  for (int i = 0; i < 6; ++i) six[i] = e.split_poles[i];
  for (const std::string& model : e.models) {
    const auto plant = make_plant(model, e.robot, e.model_options, e.source);
    for (const auto& [balance, heading] : pole_splits(six)) {
      ControllerSpec spec;
      PolePlacementOptions& poles = spec.kind<PolePlacementOptions>();
      poles.balance_poles.clear();
      poles.heading_poles.clear();
      for (int i = 0; i < balance.size(); ++i) poles.balance_poles.push_back(balance[i].real());
      for (int i = 0; i < heading.size(); ++i) poles.heading_poles.push_back(heading[i].real());
      const auto controller =
          build_controller(spec, context.nominal_linearizations.at(model), e.source);
      const Trajectory traj =
          simulate(*plant, *controller, e.scenarios.front().scenario, e.source, context.stop);
      const RunMetrics m = compute_metrics(traj);
      std::vector<std::string> row{model, join(poles.heading_poles), join(poles.balance_poles),
                                   to_string(traj.status), traj.reason};
      for (const MetricColumn& c : metric_columns())
        row.push_back(c.value ? format_number(m.*c.value) : format_number(m.*c.maybe));
      t.rows.push_back(row);
      log << "twip: split " << model << " heading {" << row[1] << "}: " << row[3] << "\n";
    }
  }
  return t;
}

}  // namespace

int run_experiment(const Experiment& e, const std::string& out_dir, std::ostream& log,
                   const RunOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count)
    throw input_error("command line", "--shard",
                      std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count),
                      "expected I/N with 1 <= I <= N");
  const RunPlan plan(e);
  if (options.only_run >= plan.run_count())
    throw input_error("command line", "--run", std::to_string(options.only_run),
                      "the experiment has runs 0.." + std::to_string(plan.run_count() - 1));
  const int jobs = options.jobs > 0 ? options.jobs
                                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // (experiment) => designs. Everything that can be refused happens before any output exists.
  RunContext context;
  context.experiment = &e;
  context.plan = &plan;
  context.out_dir = out_dir;
  context.save_trajectories = e.save_trajectories || options.only_run >= 0;
  context.compare_with_full =
      e.models.size() > 1 && std::find(e.models.begin(), e.models.end(), "full") != e.models.end();
  nlohmann::json lin;
  auto linearization = [&](const std::string& model) -> const LinearModel& {
    auto it = context.nominal_linearizations.find(model);
    if (it == context.nominal_linearizations.end()) {
      log << "twip: linearizing " << model << "\n";
      const auto plant = make_plant(model, e.robot, e.model_options, e.source);
      it = context.nominal_linearizations.emplace(model, plant->linearize()).first;
      lin["models"][model] = to_json(it->second);
    }
    return it->second;
  };
  for (const std::string& model : e.models) linearization(model);
  for (const ControllerSpec& spec : e.controllers) {
    std::vector<DesignedController> per_model;
    std::map<std::string, GainMatrix> gain_by_design_model;  // one design (or gain file read) each
    for (const std::string& model : e.models) {
      DesignedController d;
      d.design_model = spec.design_model.empty() ? model : spec.design_model;
      d.design = linearization(d.design_model);
      auto known = gain_by_design_model.find(d.design_model);
      if (known == gain_by_design_model.end())
        known = gain_by_design_model.emplace(d.design_model, design_gain(spec, d.design, e.source)).first;
      d.K = known->second;
      build_controller_with_gain(spec, d.K, d.design, e.source);  // refuses a singular C B now
      const LinearModel& run = linearization(model);
      // The verdict uses the same rate as runs.csv's closed_loop_max_real_1ps (exact ZOH for a
      // sampled controller), so the report's tables cannot disagree; the poles are continuous.
      const double period_s = spec.options.sample_period_s;
      lin["designs"].push_back(
          {{"model", model}, {"controller", spec.label}, {"design_model", d.design_model},
           {"K", to_json(Eigen::MatrixXd(d.K))},
           {"closed_loop_poles", poles_json(Eigen::MatrixXd(run.A - run.B * d.K).eigenvalues())},
           {"control_dt_s", period_s},
           {"closed_loop_max_real_1ps", closed_loop_rate(run.A, run.B, d.K, period_s)}});
      per_model.push_back(d);
    }
    context.designed.push_back(per_model);
  }

  context.stop = options.stop;
  const std::string experiment_json = dump_experiment(e);
  const Previous previous =
      options.resume ? read_previous(out_dir, experiment_json, context) : Previous{};
  ensure_directory(out_dir);
  if (context.save_trajectories) ensure_directory(out_dir + "/trajectories");
  write_file_atomically(out_dir + "/experiment.json", experiment_json);
  const std::string interrupted_marker = out_dir + "/interrupted.json";
  // (phase, done, total) => interrupted.json, then Interrupted for the caller: the tables
  // written so far are complete rows; --resume runs only the missing ones.
  auto interrupted = [&](const std::string& phase, long done_runs, long total_runs) {
    write_file_atomically(interrupted_marker,
                          nlohmann::json({{"phase", phase}, {"runs_done", done_runs},
                                          {"runs_total", total_runs}}).dump(2) + "\n");
    throw Interrupted("interrupted during the " + phase + ": " + std::to_string(done_runs) +
                      " of " + std::to_string(total_runs) + " runs are kept in " + out_dir +
                      "; rerun with --resume to finish");
  };
  write_file_atomically(out_dir + "/linearizations.json", lin.dump(2) + "\n");

  // The groups of this shard: I-1, I-1+N, ... (or the one group of --run).
  const long first = options.only_run >= 0 ? options.only_run / plan.models() : options.shard_index - 1;
  const long stride = options.only_run >= 0 ? plan.group_count() : options.shard_count;
  const long groups = first < plan.group_count() ? (plan.group_count() - 1 - first) / stride + 1 : 0;
  auto group_of = [&](long k) { return plan.group(first + k * stride); };
  log << "twip: " << e.name << ": " << groups * plan.models() << " runs"
      << (options.shard_count > 1 ? " (shard " + std::to_string(options.shard_index) + "/" +
                                        std::to_string(options.shard_count) + ")"
                                  : std::string())
      << " on " << jobs << " thread" << (jobs > 1 ? "s" : "") << "\n";

  // (designs, plan) => runs.csv, streamed in run order.
  Progress progress(log, "runs", groups * plan.models(), options.progress);
  {
    const std::vector<std::string> header = runs_header(context);
    const size_t status = std::find(header.begin(), header.end(), "status") - header.begin();
    AtomicFile runs_csv(out_dir + "/runs.csv");
    runs_csv.stream() << csv_line(header) << "\n";
    long written = 0;
    const bool complete = run_units(
        context, groups, jobs,
        [&](Worker& w, long k) {
          const RunGroup g = group_of(k);
          const auto kept = previous.groups.find(g.index);
          return kept != previous.groups.end() ? kept->second : w.run_group(g);
        },
        [&](const Rows& rows) {
          long failures = 0;
          for (const auto& row : rows) {
            runs_csv.stream() << csv_line(row) << "\n";
            failures += row[status] != "ok";
          }
          written += static_cast<long>(rows.size());
          progress.add(static_cast<long>(rows.size()), failures);
        });
    runs_csv.commit();
    if (!complete) interrupted("runs", written, groups * plan.models());
  }

  if (e.bisection && options.only_run < 0) {
    const Bisection& b = *e.bisection;
    auto bisected = [&](const RunGroup& g) {
      return b.scenarios.empty() || std::find(b.scenarios.begin(), b.scenarios.end(),
                                              e.scenarios[g.scenario].name) != b.scenarios.end();
    };
    long units = 0;
    for (long k = 0; k < groups; ++k) units += bisected(group_of(k)) ? plan.models() : 0;
    Progress bisect_progress(log, "bisections", units, options.progress);
    AtomicFile table(out_dir + "/bisection.csv");
    table.stream() << csv_line(bisection_header(context)) << "\n";
    long written = 0;
    const bool complete = run_units(
        context, groups * plan.models(), jobs,
        [&](Worker& w, long k) -> Rows {
          const RunGroup g = group_of(k / plan.models());
          if (!bisected(g)) return {};
          const int model = static_cast<int>(k % plan.models());
          const auto kept = previous.bisections.find({g.index, e.models[model]});
          if (kept != previous.bisections.end()) return {kept->second};
          return {w.bisect(g, model)};
        },
        [&](const Rows& rows) {
          for (const auto& row : rows) table.stream() << csv_line(row) << "\n";
          written += static_cast<long>(rows.size());
          if (!rows.empty()) bisect_progress.add(1, rows.front()[rows.front().size() - 2] == "error");
        });
    table.commit();
    if (!complete) interrupted("bisections", written, units);
  }

  if (e.pole_split_study && options.shard_index == 1 && options.only_run < 0 &&
      !(options.resume && previous.splits)) {
    try {
      write_file_atomically(out_dir + "/pole_splits.csv", to_csv(pole_split_table(e, context, log)));
    } catch (const Interrupted&) {
      interrupted("pole splits", 0, 6 * static_cast<long>(e.models.size()));
    }
  }
  std::error_code no_marker;
  std::filesystem::remove(interrupted_marker, no_marker);

  if (options.shard_count == 1 && options.only_run < 0 && options.write_report)
    report::write_report(out_dir, log);
  else log << "twip: wrote the tables of this share under " << out_dir
           << " (twip merge makes the report)\n";
  return static_cast<int>(std::min<long>(progress.failures(), 1 << 30));
}

}  // namespace twip
