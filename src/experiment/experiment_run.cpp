// Runs an experiment: (model, controller) pairs => trajectories, metrics, figures, report.
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "report.hpp"
#include "twip/controllers/pismc.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/results.hpp"

namespace twip {
namespace {

GainMatrix feedback_part(const Controller& c) {
  if (auto* sf = dynamic_cast<const StateFeedback*>(&c)) return sf->gain();
  if (auto* sm = dynamic_cast<const Pismc*>(&c)) return sm->design().K;
  return GainMatrix::Zero();
}

nlohmann::json run_json(const report::RunRecord& r) {
  return {{"model", r.model},
          {"controller", r.controller},
          {"status", r.status},
          {"reason", r.reason},
          {"trajectory", r.trajectory_csv},
          {"metrics", to_json(r.metrics)},
          {"integrator", {{"steps", r.stats.steps},
                          {"failed_steps", r.stats.failed_steps},
                          {"rhs_evaluations", r.stats.rhs_evaluations},
                          {"projections", r.stats.projections}}}};
}

std::string join_poles(const std::vector<double>& p) {
  std::ostringstream o;
  for (size_t i = 0; i < p.size(); ++i) o << (i ? " " : "") << p[i];
  return o.str();
}

/// Runs the plotting script; figures are optional output, so failure is a warning.
std::vector<std::string> make_figures(const std::string& out_dir, std::ostream& log) {
  const std::string command = std::string("/usr/bin/python3 '") + TWIP_PLOT_SCRIPT + "' '" +
                              out_dir + "' > '" + out_dir + "/figures.log' 2>&1";
  if (std::system(command.c_str()) != 0) {
    log << "twip: warning: plotting failed, see " << out_dir << "/figures.log\n";
    return {};
  }
  std::vector<std::string> figures;
  for (const auto& entry : std::filesystem::directory_iterator(out_dir + "/figures"))
    if (entry.path().extension() == ".png")
      figures.push_back("figures/" + entry.path().filename().string());
  std::sort(figures.begin(), figures.end());
  return figures;
}

}  // namespace

int run_experiment(const Experiment& e, const std::string& out_dir, std::ostream& log) {
  report::Results results;
  results.experiment = &e;

  // One plant per model, built on first use: run models and design-only models alike.
  std::map<std::string, std::unique_ptr<Plant>> plants;
  auto plant_for = [&](const std::string& model) -> Plant& {
    auto& plant = plants[model];
    if (!plant) plant = make_plant(model, e.robot, e.model_options, e.source);
    return *plant;
  };
  // Linearizations of every run model and every design model, each computed once.
  std::map<std::string, LinearModel> linear;
  auto linearization = [&](const std::string& model) -> const LinearModel& {
    auto it = linear.find(model);
    if (it == linear.end()) {
      log << "twip: linearizing " << model << "\n";
      it = linear.emplace(model, plant_for(model).linearize()).first;
      results.linearizations.emplace_back(model, it->second);
    }
    return it->second;
  };

  // (experiment) => (plants, controllers): everything that can be refused is built before
  // any output exists, so a bad spec leaves no partial results behind.
  struct Job {
    std::string model;
    const ControllerSpec* spec;
    std::unique_ptr<Controller> controller;
  };
  std::vector<Job> jobs;
  for (const std::string& model : e.models) {
    const LinearModel& run_lin = linearization(model);
    for (const ControllerSpec& spec : e.controllers) {
      const std::string design_model = spec.design_model.empty() ? model : spec.design_model;
      auto controller = build_controller(spec, linearization(design_model), e.source);
      const GainMatrix K = feedback_part(*controller);
      results.designs.push_back({model, spec.label, design_model, K,
                                 Eigen::MatrixXd(run_lin.A - run_lin.B * K).eigenvalues()});
      jobs.push_back({model, &spec, std::move(controller)});
    }
  }

  // (plants, controllers, scenario) => trajectories
  ensure_directory(out_dir + "/trajectories");
  int failures = 0;
  for (const Job& job : jobs) {
    log << "twip: " << job.model << " / " << job.spec->label << " ... " << std::flush;
    const Trajectory traj = simulate(plant_for(job.model), *job.controller, e.scenario, e.source);
    report::RunRecord r{job.model, job.spec->label, to_string(traj.status), traj.reason,
                        compute_metrics(traj),
                        "trajectories/" + job.model + "_" + job.spec->label + ".csv", traj.stats,
                        {}, {}};
    for (const Observation& o : traj.samples) {
      r.pitch_rad.push_back(o.y[kPitch]);
      r.s_m.push_back(o.y[kS]);
    }
    write_trajectory_csv(traj, out_dir + "/" + r.trajectory_csv);
    log << r.status << (r.reason.empty() ? "" : " (" + r.reason + ")") << "\n";
    if (traj.status != RunStatus::ok) ++failures;
    results.runs.push_back(r);
  }

  if (e.pole_split_study) {
    Eigen::VectorXcd six(6);
    for (int i = 0; i < 6; ++i) six[i] = e.split_poles[i];
    for (const std::string& model : e.models) {
      Plant& plant = plant_for(model);
      for (const auto& [balance, heading] : pole_splits(six)) {
        ControllerSpec spec;
        spec.balance_poles.clear();
        spec.heading_poles.clear();
        for (int i = 0; i < balance.size(); ++i) spec.balance_poles.push_back(balance[i].real());
        for (int i = 0; i < heading.size(); ++i) spec.heading_poles.push_back(heading[i].real());
        const auto controller = build_controller(spec, linearization(model), e.source);
        const Trajectory traj = simulate(plant, *controller, e.scenario, e.source);
        results.splits.push_back({model, spec.balance_poles, spec.heading_poles,
                                  to_string(traj.status), compute_metrics(traj)});
        log << "twip: split " << model << " heading {" << join_poles(spec.heading_poles)
            << "}: " << to_string(traj.status) << "\n";
      }
    }
  }

  nlohmann::json metrics = {{"experiment", e.name}, {"source", e.source}};
  for (const auto& r : results.runs) metrics["runs"].push_back(run_json(r));
  for (const auto& s : results.splits)
    metrics["pole_splits"].push_back({{"model", s.model},
                                      {"balance_poles", s.balance_poles},
                                      {"heading_poles", s.heading_poles},
                                      {"status", s.status},
                                      {"metrics", to_json(s.metrics)}});
  write_file_atomically(out_dir + "/metrics.json", metrics.dump(2) + "\n");

  nlohmann::json lin;
  for (const auto& [model, l] : results.linearizations) lin[model] = to_json(l);
  for (const auto& d : results.designs)
    lin["gains"][d.model][d.controller] = {{"design_model", d.design_model},
                                           {"K", to_json(Eigen::MatrixXd(d.K))}};
  write_file_atomically(out_dir + "/linearizations.json", lin.dump(2) + "\n");

  results.figures = make_figures(out_dir, log);
  const std::string markdown = e.report == "paper" ? report::paper_report_markdown(results)
                                                   : report::generic_report_markdown(results);
  write_file_atomically(out_dir + "/report.md", markdown);
  log << "twip: wrote " << out_dir << "/report.md (" << results.runs.size() << " runs, "
      << failures << " not ok)\n";
  return failures;
}

}  // namespace twip
