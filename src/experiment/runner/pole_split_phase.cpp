#include "pole_split_phase.hpp"

#include "twip/design/control_design.hpp"

namespace twip {
namespace {

std::vector<std::pair<Eigen::VectorXcd, Eigen::VectorXcd>> splits_of(const Experiment& e) {
  Eigen::VectorXcd six(6);
  for (int i = 0; i < 6; ++i) six[i] = e.split_poles[i];
  return pole_splits(six);
}

std::vector<double> real_parts(const Eigen::VectorXcd& poles) {
  std::vector<double> values;
  for (int i = 0; i < poles.size(); ++i) values.push_back(poles[i].real());
  return values;
}

}  // namespace

long pole_split_run_count(const Experiment& e) {
  return static_cast<long>(splits_of(e).size() * e.models.size());
}

std::vector<PoleSplitRecord> pole_split_records(const Experiment& e, const RunContext& context,
                                                std::ostream& log) {
  std::vector<PoleSplitRecord> records;
  const auto splits = splits_of(e);
  for (const std::string& model : e.models) {
    const auto plant = make_plant(model, e.robot, e.model_options, e.source);
    for (const auto& [balance, heading] : splits) {
      ControllerSpec spec;
      PolePlacementOptions& poles = spec.kind<PolePlacementOptions>();
      poles.balance_poles = real_parts(balance);
      poles.heading_poles = real_parts(heading);
      const auto controller =
          build_controller(spec, context.nominal_linearizations.at(model), e.source);
      const Trajectory traj =
          simulate(*plant, *controller, e.scenarios.front().scenario, e.source, context.stop);
      PoleSplitRecord r{model, poles.heading_poles, poles.balance_poles,
                        record_status(traj.status), traj.reason, compute_metrics(traj)};
      log << "twip: split " << model << " heading {" << space_separated(r.heading_poles)
          << "}: " << to_string(r.status) << "\n";
      records.push_back(std::move(r));
    }
  }
  return records;
}

}  // namespace twip
