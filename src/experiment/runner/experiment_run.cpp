// Runs an experiment (data flow):
//   (experiment)                 => designs: nominal linearizations, gains     [main thread]
//   (designs, plan, shard)       => rows of runs.csv, bisection.csv            [worker threads]
//   (pole_split_study)           => pole_splits.csv                            [main thread]
//   (roa, robustness)            => roa.json, robustness.json                  [main thread]
//   (output folder)              => figures, animations, report.md             (report.hpp)
#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <thread>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "../records/output_names.hpp"
#include "../reports/report.hpp"
#include "analysis_phase.hpp"
#include "pole_split_phase.hpp"
#include "run_units.hpp"
#include "run_worker.hpp"
#include "twip/analysis/margins_output.hpp"
#include "twip/cpu_count.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/input_file.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_checks.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/folder_lock.hpp"
#include "twip/io/results.hpp"
#include "twip/io/table.hpp"

namespace twip {
namespace {

// ------------------------------------------------------------------ options and designs

void check_shard(const RunOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 1 ||
      options.shard_index > options.shard_count)
    throw input_error("command line", "--shard",
                      std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count),
                      "expected I/N with 1 <= I <= N");
}

}  // namespace

void check_jobs(long jobs, const std::string& source, const std::string& key) {
  if (jobs < 0 || jobs > kMaxJobs)
    throw input_error(source, key, std::to_string(jobs),
                      "expected a whole number from 1 to " + std::to_string(kMaxJobs) + " (0: all cores)");
}

namespace {

void check_only_run(const RunOptions& options, const RunPlan& plan) {
  if (options.only_run >= plan.run_count())
    throw input_error("command line", "--run", std::to_string(options.only_run),
                      "the experiment has runs 0.." + std::to_string(plan.run_count() - 1));
}

nlohmann::json poles_json(const Eigen::VectorXcd& poles) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < poles.size(); ++i) j.push_back({poles[i].real(), poles[i].imag()});
  return j;
}

/// (experiment) => nominal linearizations and designed gains in a RunContext, and the text of
/// linearizations.json. Everything that can be refused happens here, before any output exists.
class DesignPhase {
 public:
  DesignPhase(const Experiment& e, RunContext& context, std::ostream& log)
      : e_(e), context_(context), log_(log) {}

  nlohmann::json run() {
    for (const std::string& model : e_.models) linearization(model);
    for (size_t c = 0; c < e_.controllers.size(); ++c) {
      const ControllerSpec& spec = e_.controllers[c];
      context_.designed_in_scenario.emplace_back();
      if (!spec.design_point) {
        context_.designed.push_back(design(spec));
        continue;
      }
      for (size_t s = 0; s < e_.scenarios.size(); ++s)
        context_.designed_in_scenario.back().push_back(
            design_at_point(controller_of(e_, static_cast<int>(s), static_cast<int>(c)), s));
      context_.designed.push_back(context_.designed_in_scenario.back().front());
    }
    return json_;
  }

 private:
  /// The nominal linearization of a model, made (and logged) on first use.
  const LinearModel& linearization(const std::string& model) {
    auto it = context_.nominal_linearizations.find(model);
    if (it == context_.nominal_linearizations.end()) {
      log_ << "twip: linearizing " << model << "\n";
      const auto plant = make_plant(model, e_.robot, e_.model_options, e_.source);
      it = context_.nominal_linearizations.emplace(model, plant->linearize()).first;
      json_["models"][model] = to_json(it->second);
    }
    return it->second;
  }

  /// One controller's gain per run model: one design (or gain file read) per design model
  /// (design_controller at upright rest; its linearization also logged and recorded).
  std::vector<DesignedController> design(const ControllerSpec& spec) {
    std::vector<DesignedController> per_model;
    std::map<std::string, DesignedController> by_design_model;
    for (const std::string& model : e_.models) {
      const std::string design_model = spec.design_model.empty() ? model : spec.design_model;
      linearization(design_model);
      auto known = by_design_model.find(design_model);
      if (known == by_design_model.end())
        known = by_design_model.emplace(design_model, designed(spec, model, 0.0, "design_point")).first;
      const DesignedController& d = known->second;
      const auto built = build_controller_with_gain(spec, d.K, d.design, e_.source);  // refuses a singular C B now
      json_["designs"].push_back(design_json(spec, model, d, linearization(model)));
      json_["designs"].back().update(stored_loops(*built, linearization(model), e_.robot));
      per_model.push_back(d);
    }
    return per_model;
  }

  /// A design-point controller's gain per run model in scenario `s`: the design model's trim at
  /// the point resolved there, one design per design model; the verdict at the run model's
  /// own trim.
  std::vector<DesignedController> design_at_point(const ControllerSpec& spec, size_t s) {
    const Scenario& scenario = e_.scenarios[s].scenario;
    const OperatingPoint point = resolve_design_point(spec, scenario.ground_slope_rad, e_.source);
    const std::string key = (spec.key_path.empty() ? "" : spec.key_path + ".") + "design_point";
    std::vector<DesignedController> per_model;
    std::map<std::string, DesignedController> by_design_model;
    for (const std::string& model : e_.models) {
      const std::string design_model = spec.design_model.empty() ? model : spec.design_model;
      auto known = by_design_model.find(design_model);
      if (known == by_design_model.end()) {
        log_ << "twip: trimming " << design_model << " at " << operating_point_text(point) << "\n";
        known = by_design_model.emplace(design_model, designed(spec, model, scenario.ground_slope_rad, key)).first;
      }
      const DesignedController& d = known->second;
      const auto built = build_controller_with_gain(spec, d.K, d.design, e_.source);  // refuses a singular C B now
      // The run model at its own trim there: its A, B and the sensor rows of the loops.
      const DesignedController at_point =
          linearized_design(model, e_.robot, e_.model_options, point, e_.source, key);
      const LinearModel& run = at_point.design;
      nlohmann::json j = design_json(spec, model, d, run);
      j["scenario"] = e_.scenarios[s].name;
      j["design_point"] = {{"v", point.v_mps}, {"heading_rate", point.heading_rate_radps},
                           {"slope", point.slope_rad}};
      j["trim"] = {{"pitch", d.trim->y[kPitch]}, {"V_R", d.trim->u[kVR]},
                   {"V_L", d.trim->u[kVL]}, {"residual", d.trim->residual}};
      // The loops at the point, for the report's margins (margins_report.cpp).
      j["A"] = to_json(Eigen::MatrixXd(run.A));
      j["B"] = to_json(Eigen::MatrixXd(run.B));
      j["design_A"] = to_json(Eigen::MatrixXd(d.design.A));
      j["design_B"] = to_json(Eigen::MatrixXd(d.design.B));
      j.update(stored_loops(*built, run, e_.robot,
                            {at_point.trim->y, at_point.trim->load.ground_slope_rad}));
      json_["designs"].push_back(j);
      per_model.push_back(d);
    }
    return per_model;
  }

  /// `spec` designed for run model `model` on the nominal robot (design_controller).
  DesignedController designed(const ControllerSpec& spec, const std::string& model,
                              double slope_rad, const std::string& key) const {
    return design_controller(spec, model, e_.robot, e_.model_options, slope_rad, std::nullopt,
                             DesignSite{e_.source, key});
  }

  /// {"loops": the pairing's loops for the report's margins (loops_json)}, or {"loops": null,
  /// "loops_note": why} for a controller whose loop cannot be analysed. `at`: the trim the
  /// sensor rows are taken at (upright rest by default).
  static nlohmann::json stored_loops(const Controller& c, const LinearModel& run,
                                     const RobotParams& robot, const SensorOperatingPoint& at = {}) {
    try {
      return {{"loops", loops_json(pairing_loops(c, run, robot, 0.0, at))}};
    } catch (const std::invalid_argument& e) {
      return {{"loops", nullptr}, {"loops_note", e.what()}};
    }
  }

  /// The verdict uses the same rate as runs.csv's closed_loop_max_real_1ps (exact ZOH for a
  /// sampled controller), so the report's tables cannot disagree; the poles are continuous.
  static nlohmann::json design_json(const ControllerSpec& spec, const std::string& model,
                                    const DesignedController& d, const LinearModel& run) {
    const double period_s = spec.options.sample_period_s;
    return {{"model", model}, {"controller", spec.label}, {"design_model", d.design_model},
            {"K", to_json(Eigen::MatrixXd(d.K))},
            {"closed_loop_poles", poles_json(Eigen::MatrixXd(run.A - run.B * d.K).eigenvalues())},
            {"control_dt_s", period_s},
            {"closed_loop_max_real_1ps", closed_loop_rate(run.A, run.B, d.K, period_s)}};
  }

  const Experiment& e_;
  RunContext& context_;
  std::ostream& log_;
  nlohmann::json json_;
};

// ------------------------------------------------------------------ --resume

/// Records of an earlier (interrupted) run of the same experiment, for --resume.
struct Previous {
  std::map<long, std::vector<RunRecord>> groups;  ///< complete groups of runs.csv
  std::map<std::pair<long, std::string>, BisectionRecord> bisections;  ///< (group, model)
  bool splits = false;
  bool roa = false, robustness = false;  ///< roa.json, robustness.json complete
};

/// A table of the earlier run, read with this experiment's columns (validated).
template <class Record>
std::vector<Record> previous_records(const std::string& path, const Columns<Record>& columns) {
  const Table t = read_csv_file(path);
  if (t.header != column_names(columns))
    throw input_error(path, "header", "", "not the columns of this experiment");
  return read_records(columns, t, path);
}

/// Refuses (InputError, exit 2) an experiment.json of another format version than this twip
/// writes: its layout differs, so the byte comparison below would only say "another
/// experiment". A file without the key is version 1 (written before versions were recorded);
/// one that is not JSON is left to that comparison.
void check_format_version(const std::string& path, const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return;
  const nlohmann::json found = j.value("format_version", nlohmann::json(1));
  if (found == nlohmann::json(kOutputFormatVersion)) return;
  throw input_error(path, "format_version", found.dump(),
                    "the folder was written in experiment.json format version " + found.dump() +
                        " and this twip writes format version " +
                        std::to_string(kOutputFormatVersion) +
                        ": --resume cannot continue it; run without --resume to replace it "
                        "(docs/io.md, \"Format version\")");
}

/// Refuses --resume of a folder another twip version wrote (docs/cluster.md): one folder, one
/// version, as for twip merge.
void check_twip_version(const std::string& path, const std::string& written,
                        const std::string& experiment_json) {
  const nlohmann::json j = nlohmann::json::parse(written, nullptr, false);
  const nlohmann::json mine = nlohmann::json::parse(experiment_json)["twip_version"];
  if (!j.is_object() || j.value("twip_version", nlohmann::json()) == mine) return;
  throw input_error(path, "twip_version", j.value("twip_version", nlohmann::json()).dump(),
                    "the folder was written by another twip version than this one (" +
                        mine.dump() + "): --resume cannot continue it; run without --resume "
                        "to replace it");
}

Previous read_previous(const std::string& out_dir, const std::string& experiment_json,
                       const RunContext& context) {
  Previous p;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(out_dir + "/experiment.json", ec)) return p;
  const std::string written = read_input_file(out_dir + "/experiment.json", kOutputFile);
  check_format_version(out_dir + "/experiment.json", written);
  check_twip_version(out_dir + "/experiment.json", written, experiment_json);
  if (written != experiment_json)
    throw input_error(out_dir + "/experiment.json", "--resume", out_dir,
                      "the folder holds another experiment (or other --set values); run "
                      "without --resume to replace it");
  const RecordLayout layout = record_layout(context);
  if (fs::exists(out_dir + "/runs.csv", ec)) {
    for (RunRecord& r : previous_records(out_dir + "/runs.csv", run_columns(layout)))
      p.groups[r.group].push_back(std::move(r));
    for (auto it = p.groups.begin(); it != p.groups.end();)
      it = static_cast<int>(it->second.size()) == context.plan->models() ? std::next(it)
                                                                         : p.groups.erase(it);
  }
  if (fs::exists(out_dir + "/bisection.csv", ec))
    for (BisectionRecord& b : previous_records(out_dir + "/bisection.csv", bisection_columns(layout)))
      p.bisections[{b.group, b.model}] = std::move(b);
  p.splits = fs::exists(out_dir + "/pole_splits.csv", ec);
  p.roa = fs::exists(out_dir + "/" + kRoaFile, ec);  // written atomically: complete when there
  p.robustness = fs::exists(out_dir + "/" + kRobustnessFile, ec);
  return p;
}

// ------------------------------------------------------------------ the phases

/// What the phases after the designs share.
struct Phases {
  const Experiment& e;
  const RunPlan& plan;
  const RunContext& context;
  const RunOptions& options;
  const std::string& out_dir;
  std::ostream& log;
  Previous previous;
  int jobs = 1;
  long first = 0, stride = 1, groups = 0;  ///< this shard's groups: first + k stride, k < groups

  RunGroup group(long k) const { return plan.group(first + k * stride); }

  /// (phase, done, total) => interrupted.json, then Interrupted for the caller: the tables
  /// written so far are complete rows; --resume runs only the missing ones.
  [[noreturn]] void interrupted(const std::string& phase, long done_runs, long total_runs) const {
    write_file_atomically(out_dir + "/interrupted.json",
                          nlohmann::json({{"phase", phase}, {"runs_done", done_runs},
                                          {"runs_total", total_runs}}).dump(2) + "\n");
    throw Interrupted("interrupted during the " + phase + ": " + std::to_string(done_runs) +
                      " of " + std::to_string(total_runs) + " runs are kept in " + out_dir +
                      "; rerun with --resume to finish");
  }
};

/// The groups of this shard: I-1, I-1+N, ... (or the one group of --run).
void choose_groups(Phases& p) {
  const bool one = p.options.only_run >= 0;
  p.first = one ? p.options.only_run / p.plan.models() : p.options.shard_index - 1;
  p.stride = one ? p.plan.group_count() : p.options.shard_count;
  p.groups = p.first < p.plan.group_count() ? (p.plan.group_count() - 1 - p.first) / p.stride + 1 : 0;
  p.log << "twip: " << p.e.name << ": " << p.groups * p.plan.models() << " runs"
        << (p.options.shard_count > 1 ? " (shard " + std::to_string(p.options.shard_index) + "/" +
                                            std::to_string(p.options.shard_count) + ")"
                                      : std::string())
        << " on " << p.jobs << " thread" << (p.jobs > 1 ? "s" : "") << "\n";
}

/// A table streamed record by record into its file (AtomicFile: in place only on commit()).
template <class Record>
class RecordFile {
 public:
  RecordFile(const std::string& path, Columns<Record> columns)
      : file_(path), columns_(std::move(columns)) {
    file_.stream() << csv_line(column_names(columns_)) << "\n";
  }
  void write(const Record& record) {
    file_.stream() << csv_line(record_cells(columns_, record)) << "\n";
    ++written_;
  }
  long written() const { return written_; }
  void commit() { file_.commit(); }

 private:
  AtomicFile file_;
  Columns<Record> columns_;
  long written_ = 0;
};

/// (designs, plan) => runs.csv, streamed in run order. Returns the runs not ok.
long runs_phase(const Phases& p) {
  const long total = p.groups * p.plan.models();
  Progress progress(p.log, "runs", total, p.options.progress);
  RecordFile<RunRecord> runs_csv(p.out_dir + "/runs.csv", run_columns(record_layout(p.context)));
  const bool complete = run_units(
      p.context, p.groups, p.jobs,
      [&](Worker& w, long k) {
        const RunGroup g = p.group(k);
        const auto kept = p.previous.groups.find(g.index);
        return UnitOutput{kept != p.previous.groups.end() ? kept->second : w.run_group(g), {}};
      },
      [&](const UnitOutput& out) {
        long failures = 0;
        for (const RunRecord& r : out.runs) {
          runs_csv.write(r);
          failures += r.status != RecordStatus::ok;
        }
        progress.add(static_cast<long>(out.runs.size()), failures);
      });
  runs_csv.commit();
  if (!complete) p.interrupted("runs", runs_csv.written(), total);
  return progress.failures();
}

/// (designs, plan) => bisection.csv: (group, model) units, in that order.
void bisection_phase(const Phases& p) {
  const int models = p.plan.models();
  auto bisected = [&](const RunGroup& g) {
    return bisection_of(p.e, p.e.scenarios[g.scenario].name) != nullptr;
  };
  long units = 0;
  for (long k = 0; k < p.groups; ++k) units += bisected(p.group(k)) ? models : 0;
  Progress progress(p.log, "bisections", units, p.options.progress);
  RecordFile<BisectionRecord> table(p.out_dir + "/bisection.csv", bisection_columns(record_layout(p.context)));
  const bool complete = run_units(
      p.context, p.groups * models, p.jobs,
      [&](Worker& w, long k) {
        const RunGroup g = p.group(k / models);
        UnitOutput out;
        if (!bisected(g)) return out;
        const int model = static_cast<int>(k % models);
        const auto kept = p.previous.bisections.find({g.index, p.e.models[model]});
        out.bisections.push_back(kept != p.previous.bisections.end() ? kept->second : w.bisect(g, model));
        return out;
      },
      [&](const UnitOutput& out) {
        for (const BisectionRecord& r : out.bisections) {
          table.write(r);
          progress.add(1, r.outcome == BisectionOutcome::error);
        }
      });
  table.commit();
  if (!complete) p.interrupted("bisections", table.written(), units);
}

void pole_split_phase(const Phases& p) {
  try {
    write_file_atomically(p.out_dir + "/pole_splits.csv",
                          records_csv(pole_split_columns(), pole_split_records(p.e, p.context, p.log)));
  } catch (const Interrupted&) {
    p.interrupted("pole splits", 0, pole_split_run_count(p.e));
  }
}

/// (roa:, robustness:) => roa.json, robustness.json, each written whole.
void analysis_phases(const Phases& p) {
  const RunOptions& o = p.options;
  const std::atomic<bool>* stop = o.stop;
  const long total = (p.e.roa ? 1 : 0) + (p.e.robustness ? 1 : 0);
  long done = 0;  // the files complete (interrupted.json's count)
  try {
    if (p.e.roa && !(o.resume && p.previous.roa))
      write_file_atomically(p.out_dir + "/" + kRoaFile,
                            roa_entries(p.e, p.jobs, p.log, stop).dump(1) + "\n");
    done += p.e.roa ? 1 : 0;
    if (p.e.robustness && !(o.resume && p.previous.robustness))
      write_file_atomically(p.out_dir + "/" + kRobustnessFile,
                            robustness_entries(p.e, p.log, stop).dump(1) + "\n");
  } catch (const Interrupted&) {
    p.interrupted("analysis sections (roa, robustness)", done, total);
  }
}

/// experiment.json and linearizations.json (and the folders) before any run.
void write_preamble(const Phases& p, const std::string& experiment_json, const nlohmann::json& lin) {
  ensure_directory(p.out_dir);
  // The phases' whole-file tables of an earlier experiment in this folder would otherwise be
  // reported as this one's (a resumed run keeps them: experiment.json is the same).
  if (!p.options.resume)
    for (const std::string name : {"pole_splits.csv", kRoaFile, kRobustnessFile}) {
      std::error_code ec;
      std::filesystem::remove(p.out_dir + "/" + name, ec);
    }
  if (p.context.save_trajectories) ensure_directory(p.out_dir + "/trajectories");
  write_file_atomically(p.out_dir + "/experiment.json", experiment_json);
  write_file_atomically(p.out_dir + "/linearizations.json", lin.dump(2) + "\n");
}

/// The tables after the runs: bisections, pole splits (first shard only), then the report.
void later_phases(const Phases& p) {
  const RunOptions& o = p.options;
  if (!p.e.bisections.empty() && o.only_run < 0) bisection_phase(p);
  if (p.e.pole_split_study && o.shard_index == 1 && o.only_run < 0 && !(o.resume && p.previous.splits))
    pole_split_phase(p);
  if (o.shard_index == 1 && o.only_run < 0) analysis_phases(p);
  std::error_code no_marker;
  std::filesystem::remove(p.out_dir + "/interrupted.json", no_marker);
  if (o.shard_count == 1 && o.only_run < 0 && o.write_report) {
    try {
      report::write_report(p.out_dir, p.log, o.stop);
    } catch (const Interrupted&) {
      p.interrupted("report", p.groups * p.plan.models(), p.groups * p.plan.models());
    }
  } else p.log << "twip: wrote the tables of this share under " << p.out_dir
             << " (twip merge makes the report)\n";
}

}  // namespace

int run_experiment(const Experiment& e, const std::string& out_dir, std::ostream& log,
                   const RunOptions& options) {
  check_output_folder(out_dir, "command line", "-o");
  check_jobs(options.jobs, "command line", "--jobs");
  check_shard(options);
  const RunPlan plan(e);
  check_only_run(options, plan);
  RunContext context;
  context.experiment = &e;
  context.plan = &plan;
  context.out_dir = out_dir;
  context.save_trajectories = e.save_trajectories || options.only_run >= 0;
  context.compare_with_full =
      e.models.size() > 1 && std::find(e.models.begin(), e.models.end(), "full") != e.models.end();
  check_output_names(context, out_dir);
  const nlohmann::json lin = DesignPhase(e, context, log).run();
  context.stop = options.stop;
  const FolderLock lock(out_dir);  // one writer; a killed one's temporaries go now
  if (const int removed = remove_stale_temporaries(out_dir))  // said, never silent
    log << "twip: removed " << removed << " temporary file(s) of writers that no longer run from "
        << out_dir << "\n";
  warn_foreign_trajectories(foreign_trajectories(out_dir, trajectory_names(context)), out_dir, log);

  Phases phases{e, plan, context, options, out_dir, log, {}};
  phases.jobs = options.jobs > 0 ? options.jobs : usable_cpus();  // affinity, cgroup quota
  const std::string experiment_json = dump_experiment(e);
  if (options.resume) phases.previous = read_previous(out_dir, experiment_json, context);
  write_preamble(phases, experiment_json, lin);
  choose_groups(phases);
  const long failures = runs_phase(phases);
  later_phases(phases);
  return static_cast<int>(std::min<long>(failures, 1 << 30));
}

}  // namespace twip
