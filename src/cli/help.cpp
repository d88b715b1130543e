// The command table and --help (help.hpp): flags from command_flags.cpp, the model options
// from the experiment file's keys, the controller flags from the kind table.
#include "help.hpp"

#include <algorithm>

#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/format.hpp"
#include "twip/models/models.hpp"

namespace twip::cli {
namespace {

constexpr const char* kControllerHelp = R"(Controller flags: --controller KIND, then the keys of that kind in an experiment
file as flags (integral_weight is --integral-weight), each value the key's YAML value (a
list may drop its brackets: --Q 400,4,100,1,100,1; a matrix as YAML: --C "[[..6..],
[..6..]]"), checked as the file checks it (docs/experiment_files.md, "On the command
line"). A flag of another kind is refused. Every kind takes --control-dt DT, --saturation V
and --design-model NAME; control-dt defaults: pismc 0.001 without --boundary-layer, lqg and
complementary 0.005, others 0 (continuous).
)";

constexpr const char* kFooter = R"(Every command takes --quiet: no progress or status messages, only errors (results
on stdout and files are unchanged).
Units: SI, radians. Exit: 0 ok, 2 bad input,
3 (simulate) the run did not finish ok: fell or diverged, its data is still written;
run records such runs in its report and exits 0. 1 internal error.
)";

void print_synopsis(const Command& c, std::ostream& out) {
  out << "  twip " << c.name << " " << c.synopsis << "\n" << c.note;
}

/// The rows of `twip roa` and `twip robustness` (docs/robustness.md).
std::vector<Command> analysis_commands() {
  return {
      {"roa", roa_command, "--model NAME --controller KIND [KIND'S FLAGS] [FLAGS]",
       R"(           (the region of attraction of the saturated loop, by simulation through the run
            pipeline: the limit along each --ray (bisection), a --slice recovery map with its
            boundary, a Monte-Carlo --box volume with a 95% Wilson interval; recovered = ran to
            the end ok and back within --settle; docs/robustness.md)
)"},
      {"robustness", robustness_command, "--model exact --controller KIND [KIND'S FLAGS] --vary KEY=±X%,... [FLAGS]",
       R"(           (the robust stability margin k* of the linearized loop (u = -K x, or the
            controller's linear part: pismc, lqi, lqg, complementary) over the box of robot
            parameters scaled by k: an upper bound from a found destabilising point (reported)
            and, for the continuous loop, a lower bound proven by interval branch and bound
            (Routh on the characteristic polynomial; a Lyapunov certificate for pismc, lqi),
            gap <= 1%; with --control-dt the sampled loop's upper bound too;
            docs/robustness.md)
)"}};
}

std::vector<Command> identification_commands();

/// The table with the analysis rows before `merge` (after margins, the other loop analysis)
/// and the identification rows at the end.
std::vector<Command> with_analysis_commands(std::vector<Command> table) {
  const auto merge = std::find_if(table.begin(), table.end(), [](const Command& c) { return c.name == std::string("merge"); });
  const std::vector<Command> rows = analysis_commands();
  table.insert(merge, rows.begin(), rows.end());
  const std::vector<Command> identification = identification_commands();
  table.insert(table.end(), identification.begin(), identification.end());
  return table;
}

/// From logs to a calibrated model (docs/identification.md).
std::vector<Command> identification_commands() {
  return {
      {"identify", identify_command, "--model NAME --log LOG.csv [--log ...] --fit KEY,KEY [FLAGS]",
       R"(           (grey-box estimation of robot-file keys from closed-loop logs by one-step prediction
            error (Ceres): estimates, standard errors, correlation, the identifiability verdict
            naming the combinations the logs cannot separate, one-step NRMSE per channel on the
            fitting and --validate logs; -o the fitted robot file; docs/identification.md)
)"},
      {"compare", compare_command, "LOG.csv --model NAME [--controller KIND [KIND'S FLAGS]] [FLAGS]",
       R"(           (the controller run on the model from the log's first state for the log's span,
            measured vs simulated: NRMSE per measured channel; -o the two side by side as CSV;
            docs/identification.md)
)"}};
}

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> table = with_analysis_commands({
      {"trim", trim_command, "--model NAME [FLAGS]",
       R"(           (the equilibrium of a steady motion: v m/s, heading rate W rad/s, straight uphill on a
            slope of A rad; prints state [s, v, pitch, ...] and voltages [V_R, V_L] by name and
            the residual max(|v'|, |pitch''|, |heading''|); exit 2 when none exists)
)"},
      {"linearize", linearize_command, "--model NAME [FLAGS]",
       R"(           (A, B at upright rest; with --about in deviation coordinates about that trim, the
            trim included in the output; --format npz|mat -o FILE: NumPy or MATLAB arrays)
)"},
      {"design", design_command, "--model NAME --controller KIND [KIND'S FLAGS] [FLAGS]",
       R"(           (K, the design model's A and B; open- and closed-loop eigenvalues; with --control-dt
            the sampled loop's, exactly discretized with the measurement delay D as simulate runs
            it; controllability and observability ranks; PISMC's Lyapunov verdict (3.9); what
            the kind designs besides K (Kalman gain and estimator poles, LQI gain, filter
            constants); --format npz|mat -o FILE: the same values as arrays, docs/io.md)
)"},
      {"simulate", simulate_command, "--model NAME [--controller KIND [KIND'S FLAGS]] [FLAGS] -o OUT.csv",
       R"(           (one closed-loop run; pismc without --boundary-layer defaults to --control-dt 0.001;
            OUT.csv.json beside it says what the trajectory is: robot, controller and K,
            scenario, units; the sensing kinds use their defaults, docs/estimation.md)
)"},
      {"run", run_command, "EXPERIMENT.yaml [FLAGS]",
       R"(           (--set: any key path of the file, checked as the file: controllers[0].Q[0]=100,
            scenarios[1].duration=2, model_options.accuracy=1e-9, robot.chassis_mass=1.5 or just
            chassis_mass=1.5; the value is YAML: 100, [1, 2], {pitch: 0.1}, a list may drop its
            brackets; Slurm: tools/slurm/submit_study.sh; SIGINT/SIGTERM stop within a second
            keeping every finished run, exit 130/143, and --resume then runs only the missing ones)
)"},
      {"margins", margins_command, "--model NAME --controller KIND [KIND'S FLAGS] [FLAGS]",
       R"(           (loop analysis of plant + sensors + the controller's linear part at upright rest or
            --about a trim: the loop broken at each motor input (the other closed) -- gain margins
            (factors), phase margin (deg), delay margin (s), disk margin, |S| and |T| peaks -- and
            at both inputs: the MIMO symmetric and skewed disk margins, sensitivity peaks and the
            margin for a delay common to both channels. With --control-dt DT > 0 also the sampled
            loop (zero-order hold, exact discretization, measurement delay D) up to pi/DT, with the
            exact critical measurement delay; sensors at different rates: the periodic loop's
            monodromy margins. An unstable loop: verdict unstable, no margins. null: infinite or
            none; docs/control.md, "Loop analysis")
)"},
      {"merge", merge_command, "-o OUT SHARD_DIR...",
       "           (shard folders of one experiment => one run's folder)\n"},
      {"animate", animate_command, "TRAJ.csv [TRAJ2.csv] [FLAGS] -o OUT.gif",
       R"(           (the robot's geometry: --params, else the trajectory's sidecar TRAJ.csv.json, else
            the paper robot)
)"},
      {"view", view_command, "TRAJ.csv [TRAJ2.csv ...] -o VIEW.html",
       R"(           (the robot in 3-D with linked plots, up to 8 trajectories overlaid, each with its
            sidecar TRAJ.csv.json; one HTML file that opens offline in a browser, docs/viewer.md)
)"},
      {"export", export_command, "--format urdf|mjcf [FLAGS] -o OUT",
       R"(           (the robot for ROS/RViz, Drake, Pinocchio (URDF: a floating chassis and two
            continuous wheel joints, inertias from the parameters) or MuJoCo (MJCF: the mujoco
            model's own))
)"}});
  return table;
}

void print_usage(std::ostream& out) {
  out << "usage:\n";
  for (const Command& c : commands()) print_synopsis(c, out);
  out << "  twip --version\n           (the version: git describe at build time)\n"
      << "twip COMMAND --help lists the command's flags.\n" << kFooter;
}

void print_command_help(const Command& c, std::ostream& out) {
  const CommandFlags& flags = command_flags(c.name);
  out << "usage:\n";
  print_synopsis(c, out);
  out << "flags:\n" << own_flags_help(flags);
  if (flags.groups & kModelOptionFlags)
    out << "Model options (the experiment file's model_options keys, docs/experiment_files.md):\n"
        << model_option_flags_help() << "models: " << one_of(model_names()) << "\n";
  if (flags.groups & kControllerFlags)
    out << kControllerHelp << "kinds (--controller KIND) and their flags:\n" << controller_flags_help();
  out << kFooter;
}

}  // namespace twip::cli
