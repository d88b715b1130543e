// The study report's loop analysis (margins_report.hpp).
#include "margins_report.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "twip/analysis/margins_output.hpp"
#include "twip/controllers/pismc.hpp"
#include "twip/errors.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip::report {
namespace {

using json = nlohmann::json;

Eigen::MatrixXd matrix_of(const Matrix& rows) {
  Eigen::MatrixXd m(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = rows[i][j];
  return m;
}

/// A design entry of linearizations.json, analysed on the run model's linearization at the
/// design point of `at`: its own (a design-point entry's trims), or another entry's (a rest
/// design at an operating point), or, when null, at upright rest.
struct Pairing {
  const DesignEntry* design;
  const DesignEntry* at;
};

/// A pairing's loops: those the design phase stored (the controller's linear part on the run
/// model, analyse_pairing's loops), or for a rest design analysed at another entry's trims,
/// its loops with that entry's plant A, B (state-feedback loops only: a sensor loop's readings
/// would need the sensor rows at that trim; such pairings are not listed).
PairingLoops loops_of(const Pairing& pairing) {
  PairingLoops loops = *pairing.design->loops;
  if (!pairing.at || pairing.at == pairing.design) return loops;
  for (std::optional<Loop>* loop : {&loops.continuous, &loops.sampled})
    if (*loop) {
      (*loop)->A = matrix_of(pairing.at->design_point->A);
      (*loop)->B = matrix_of(pairing.at->design_point->B);
    }
  return loops;
}

/// Whether the stored loops read sensors (their measured outputs are not the state).
bool reads_sensors(const DesignEntry& design) {
  const PairingLoops& loops = *design.loops;
  const std::optional<Loop>& l = loops.sampled ? loops.sampled : loops.continuous;
  return l && l->C_m.size() > 0;
}

bool has_loop(const DesignEntry& d) {
  return d.loops && matrix_of(d.K).cwiseAbs().maxCoeff() != 0.0;
}

/// The pairings worth analysing: every design with a nonzero K ("none" has no loop) where it
/// was designed (a design-point entry at its trims, a rest design at upright rest), and each
/// rest design also at every operating point a design-point entry of the same run model
/// linearized (once per scenario), so fixed and re-designed gains compare at the same point.
std::vector<Pairing> analysed_pairings(const Inputs& in) {
  std::vector<Pairing> pairings;
  const std::vector<DesignEntry>& designs = in.linearization_record.designs;
  for (const DesignEntry& d : designs) {
    if (!has_loop(d)) continue;
    pairings.push_back({&d, d.design_point ? &d : nullptr});
    if (d.design_point || reads_sensors(d)) continue;
    std::vector<std::string> scenarios;
    for (const DesignEntry& p : designs) {
      if (!p.design_point || p.model != d.model) continue;
      const std::string& scenario = p.design_point->scenario;
      if (std::find(scenarios.begin(), scenarios.end(), scenario) != scenarios.end()) continue;
      scenarios.push_back(scenario);
      pairings.push_back({&d, &p});
    }
  }
  return pairings;
}

/// "lqr / full", with the operating point's scenario when analysed at one.
std::string pairing_label(const Pairing& p) {
  const DesignEntry& d = *p.design;
  std::string label = d.controller + " / " + d.model;
  if (!p.at) return label;
  const std::string& scenario = p.at->design_point->scenario;
  return label + (p.at == p.design ? " (" + scenario + ")" : " (rest design at " + scenario + "'s trim)");
}

std::string cell(const json& v, double scale = 1.0, int digits = 3, const char* null = "∞") {
  return v.is_null() ? null : num(v.get<double>() * scale, digits);
}

/// The disk of skew sigma as "alpha (gain lower–upper)".
std::string skewed_cell(const json& disk) {
  return cell(disk["alpha"]) + " (" + num(disk["gain_lower"].get<double>()) + "–" +
         cell(disk["gain_upper"]) + ")";
}

/// "| pairing | loop | stable | GM V_R | PM V_R | DM V_R | GM V_L | ... | disk | skewed | |S| |
/// |T| | common DM |"; a loop that does not exist (a sampled-only controller's continuous
/// loop) or is unstable has no margins: dashes.
std::string margins_row(const std::string& pairing, const std::string& loop, const json& m) {
  std::ostringstream o;
  o << "| " << pairing << " | " << loop << " | ";
  if (m.is_null() || !m["stable"].get<bool>()) {
    o << (m.is_null() ? "– (runs sampled only)" : "**no**");
    for (int i = 0; i < 11; ++i) o << " | –";
    o << " |\n";
    return o.str();
  }
  // A periodic loop's nulls are "not computed" (its "periodic" note says why), not infinite.
  const char* none = m.contains("periodic") ? "n/a" : "∞";
  o << (m.contains("periodic") ? "yes (N = " + m["periodic"]["hyperperiod_steps"].dump() +
                                     "-periodic; disks: lower bounds)"
                               : std::string("yes"));
  for (const char* input : {"V_R", "V_L"}) {
    const json& l = m["per_input"][input];
    o << " | " << cell(l["gain_margin_lower"], 1.0, 3, none) << "–"
      << cell(l["gain_margin_upper"], 1.0, 3, none) << " | " << cell(l["phase_margin_deg"], 1.0, 3)
      << " | " << cell(l["delay_margin_s"], 1e3, 3, none);
  }
  const json& mimo = m["mimo"];
  o << " | " << cell(mimo["disk_margin"]) << " (×" << cell(mimo["disk_gain_margin"]) << ", "
    << num(mimo["disk_phase_margin_deg"].get<double>()) << "°) | "
    << skewed_cell(mimo["skewed_disks"][0]) << " / " << skewed_cell(mimo["skewed_disks"][2])
    << " | " << cell(mimo["sensitivity_peak"]) << " | " << cell(mimo["complementary_peak"])
    << " | " << cell(mimo["common_delay_margin_s"], 1e3, 3, none) << " |\n";
  return o.str();
}

}  // namespace

void write_margin_data(const Inputs& in, const std::string& out_dir, std::ostream& log) try {
  if (in.record.report == "paper") return;
  ensure_directory(out_dir + "/margins");
  json index = json::array();
  const std::vector<Pairing> pairings = analysed_pairings(in);
  for (size_t i = 0; i < pairings.size(); ++i) {
    const PairingLoops loops = loops_of(pairings[i]);
    if (loops.sampled && is_periodic(*loops.sampled)) continue;  // no transfer function: no Bode
    const std::string file = "margins/pairing_" + std::to_string(i) + ".csv";
    write_file_atomically(out_dir + "/" + file, frequency_response_csv(loops));
    index.push_back({{"file", file}, {"figure", "figures/margins_" + std::to_string(i) + ".png"},
                     {"controller", pairings[i].design->controller},
                     {"model", pairings[i].design->model}, {"label", pairing_label(pairings[i])}});
  }
  write_file_atomically(out_dir + "/margins/index.json", index.dump(2) + "\n");
} catch (const InputError& e) {
  log << "twip: warning: loop-analysis data not written: " << e.what() << "\n";
}

std::string margins_section(const Inputs& in) {
  const std::vector<Pairing> pairings = analysed_pairings(in);
  if (pairings.empty()) return "";
  std::ostringstream o;
  o << "## Loop analysis (margins)\n\nNominal robot at upright rest (a design-point "
       "controller at its scenario's trim, and each state-feedback rest design also at those "
       "trims, labelled), the run model's linearization under the controller's linear part "
       "(Controller::linear_part: pp, lqr, gains static; lqi with its integrator; lqg its Kalman "
       "filter and complementary its filter, odometry and velocity filter, reading the run "
       "model's linearized sensors; PISMC its linear part inside the boundary layer, or its "
       "equivalent control -K e when phi = 0), broken at each motor input with the "
       "other loop closed: gain margin as the factor range [lower–upper] keeping the loop "
       "stable, phase margin (deg), delay margin (ms); MIMO, both inputs at once: the symmetric "
       "disk margin alpha (its guaranteed simultaneous gain factor and phase), the skewed disks "
       "sigma = -1 (gains 1 - alpha .. 1 + alpha) and +1 (gains 1/(1 + alpha) .. 1/(1 - alpha)) "
       "with their gain ranges, the peaks of "
       "sigma_max(S) and sigma_max(T), and the delay margin for a delay common to both channels "
       "(ms). The sampled loop is the exact zero-order-hold discretization up to pi/T, with the "
       "sensors' own delay only. ∞: no crossover; –: no margins (an unstable loop, or the "
       "continuous loop of a kind that runs sampled only); n/a: not computed for an N-periodic "
       "loop (sensors at different rates: monodromy margins, lifted-loop disks as lower bounds, "
       "no Bode figure). Definitions: docs/control.md, \"Loop "
       "analysis\"; the same with a delay: `twip margins`.\n\n"
       "| controller / model | loop | stable | GM V_R | PM V_R | DM V_R | GM V_L | PM V_L | "
       "DM V_L | disk (gain ×, phase) | skewed disk σ −1 / +1 (gains) | peak S | peak T | common DM |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Pairing& p : pairings) {
    const json m = pairing_margins_json(loops_of(p), false);
    const std::string pairing = pairing_label(p);
    o << margins_row(pairing, "continuous", m["continuous"]);
    if (m.contains("sampled"))
      o << margins_row(pairing, "T = " + num(p.design->control_dt_s * 1e3) + " ms",
                       m["sampled"]);
  }
  o << "\nBode (loop at each input) and Nyquist figures, one per pairing in the order above:";
  for (const std::string& f : in.figures)
    if (f.rfind("figures/margins_", 0) == 0) o << " [" << f << "](" << f << ")";
  o << "\n\n";
  return o.str();
}

}  // namespace twip::report
