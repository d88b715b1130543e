// twip command line: dispatches to the sub-commands (commands.hpp). Usage: twip --help,
// twip COMMAND --help.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "model_flags.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/format.hpp"
#include "twip/models/models.hpp"
#include "twip/version.hpp"

namespace {

/// What a command's --help adds below its usage: the sections of the flags it takes.
enum HelpSections : unsigned {
  kNone = 0,
  kModelOptions = 1,  ///< --accuracy, ..., --mujoco-* (and the models' names)
  kController = 2,    ///< --controller KIND and the kinds' flags, from the kind table
};

struct Command {
  const char* name;
  int (*run)(int, char**, std::ostream&);
  const char* usage;
  unsigned sections = kNone;
};

constexpr const char* kDesignUsage = R"(  twip design --model NAME --controller KIND [KIND'S FLAGS] [--params FILE] [--set k=v ...]
              [--design-model NAME] [--about v=..,heading_rate=..,slope=..]
              [--control-dt DT [--delay D]] [--format json|npz|mat [-o FILE]] --json
           (K, the design model's A and B; open- and closed-loop eigenvalues; with --control-dt the sampled loop's, exactly
            discretized with the measurement delay D as simulate runs it; controllability and
            observability ranks; PISMC's Lyapunov verdict (3.9). --format npz|mat -o FILE: the same values
            as NumPy .npz or MATLAB .mat arrays, docs/io.md)
)";

constexpr const char* kAnimateUsage = R"(  twip animate TRAJ.csv [TRAJ2.csv --labels A,B] [--params FILE] [--fps N] [--speed X]
               [--max-frames N] -o OUT.gif
           (the robot's geometry: --params, else the trajectory's sidecar TRAJ.csv.json, else
            the paper robot)
)";

constexpr const char* kExportUsage = R"(  twip export --format urdf|mjcf [--params FILE] [--set k=v ...] -o OUT
           (the robot for ROS/RViz, Drake, Pinocchio (URDF: chassis and two continuous wheel
            joints, inertias from the parameters) or MuJoCo (MJCF: the mujoco model's own))
)";

const std::vector<Command>& commands() {
  using namespace twip::cli;
  static const std::vector<Command> table{
      {"trim", trim_command, R"(  twip trim --model NAME [--params FILE] [--set k=v ...] [--v V] [--heading-rate W]
            [--slope A] --json
           (the equilibrium of a steady motion: v m/s, heading rate W rad/s, straight uphill on a
            slope of A rad; prints state [s, v, pitch, ...] and voltages [V_R, V_L] by name and
            the residual max(|v'|, |pitch''|, |heading''|); exit 2 when none exists)
)", kModelOptions},
      {"linearize", linearize_command, R"(  twip linearize --model NAME [--params FILE] [--set k=v ...]
                 [--about v=..,heading_rate=..,slope=..] [--format json|npz|mat [-o FILE]] --json
           (A, B at upright rest; with --about in deviation coordinates about that trim, the
            trim included in the output)
)", kModelOptions},
      {"design", design_command, kDesignUsage, kModelOptions | kController},
      {"simulate", simulate_command, R"(  twip simulate --model NAME [--params FILE] [--set k=v ...]
                [--x0 s=..,v=..,pitch=..,pitch_rate=..,heading=..,heading_rate=..]
                [--controller KIND [KIND'S FLAGS]] [--design-model NAME]
                [--voltage-offset R=V,L=V,from=T] [--duration T] [--stop-pitch RAD]
                [--control-dt DT] [--sample-dt DT] [--saturation V]
                [--accuracy TOL] [--integrator NAME]
                [--max-steps-per-run N] [--about v=V,heading_rate=W,slope=A] -o OUT.csv
                (pismc without --boundary-layer defaults to --control-dt 0.001; --about: u = u_trim
                 - K (y - y_ref) designed at that trim, s_ref = V t, heading_ref = W t, on slope A;
                 OUT.csv.json beside it says what the trajectory is: robot, controller and K,
                 scenario, units; the sensing kinds use their defaults, docs/estimation.md)
)", kModelOptions | kController},
      {"run", run_command, R"(  twip run EXPERIMENT.yaml [-o DIR] [--set KEY=VALUE ...] [--jobs N] [--shard I/N] [--run INDEX]
           [--dump] [--quiet] [--no-report] [--resume]
           (--set: any key path of the file, set before it is read and checked as the
            file: controllers[0].Q[0]=100, scenarios[1].duration=2, model_options.accuracy=1e-9,
            robot.chassis_mass=1.5 or just chassis_mass=1.5 (a robot parameter); the value is
            YAML: 100, [1, 2], {pitch: 0.1}, a list may drop its brackets;
            --jobs: threads, default the CPUs it may run on (affinity, cgroup quota),
            same results for any N; --shard: only shard I of N, for job arrays (Slurm:
            tools/slurm/submit_study.sh); --run: only that run's group, trajectories saved;
            --dump: print the resolved experiment as JSON and exit; SIGINT/SIGTERM stop
            within a second keeping every finished run, exit 130/143, and --resume
            then runs only the missing ones)
)"},
      {"margins", margins_command, R"(  twip margins --model NAME --controller KIND [KIND'S FLAGS] [--params FILE] [--set k=v ...]
               [--design-model NAME] [--control-dt DT] [--delay D] [--bode FILE.csv] [--json]
           (loop analysis at upright rest on the model's linearization: the loop broken at each
            motor input (the other closed) -- gain margins (factors), phase margin (deg), delay
            margin (s), disk margin, |S| and |T| peaks -- and at both inputs: the MIMO
            symmetric disk margin (mu over independent perturbations of both inputs),
            sensitivity peaks and the margin for a delay common to both channels. With
            --control-dt DT > 0 also the sampled loop (zero-order hold, exact discretization,
            measurement delay D s, as simulate runs it) up to pi/DT, with the exact critical
            measurement delay. pismc: its linear part inside the boundary layer
            (--boundary-layer PHI > 0), else its equivalent control -K e. null: infinite or
            none. --bode writes the frequency responses; docs/control.md, "Loop analysis")
)", kModelOptions | kController},
      {"merge", merge_command, R"(  twip merge -o OUT SHARD_DIR...   (shard folders of one experiment => one run's folder)
)"},
      {"animate", animate_command, kAnimateUsage},
      {"export", export_command, kExportUsage}};
  return table;
}

constexpr const char* kModelOptionsHelp =
    "Model options (the experiment file's model_options keys, docs/experiment_files.md):\n";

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

bool is_help(const char* arg) { return !std::strcmp(arg, "--help") || !std::strcmp(arg, "-h"); }

/// argv without its --quiet switches (after the command word), and whether there was one.
std::pair<std::vector<char*>, bool> without_quiet(int argc, char** argv) {
  std::vector<char*> kept(argv, argv + std::min(argc, 2));
  bool quiet = false;
  for (int i = 2; i < argc; ++i) {
    const bool is_quiet = !std::strcmp(argv[i], "--quiet");
    quiet = quiet || is_quiet;
    if (!is_quiet) kept.push_back(argv[i]);
  }
  kept.push_back(nullptr);
  return {kept, quiet};
}

/// The help's last lines: the sections of the flags the commands take (the kinds' flags from
/// the kind table), exit codes.
void print_footer(unsigned sections) {
  if (sections & kModelOptions)
    std::cout << kModelOptionsHelp << twip::cli::model_option_flags_help()
              << "models: " << twip::one_of(twip::model_names()) << "\n";
  if (sections & kController)
    std::cout << kControllerHelp << "kinds (--controller KIND) and their flags:\n"
              << twip::controller_flags_help();
  std::cout << kFooter;
}

/// An error message as one short line, whatever the layers below quoted: every ": "-separated
/// part longer than 200 characters (a pasted 100 KB --model or --set key) is shortened as
/// shorten_for_message does, control characters become '?'.
std::string message_line(const std::string& message) {
  std::string out;
  for (std::size_t at = 0; at <= message.size();) {
    const std::size_t end = std::min(message.find(": ", at), message.size());
    const std::string part = message.substr(at, end - at);
    out += part.size() > 200 ? twip::shorten_for_message(part) : part;
    if (end >= message.size()) break;
    out += ": ";
    at = end + 2;
  }
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace twip;
  if (argc < 2 || is_help(argv[1])) {
    std::cout << "usage:\n";
    unsigned sections = kNone;
    for (const Command& c : commands()) std::cout << c.usage, sections |= c.sections;
    std::cout << "  twip --version                  (the version: git describe at build time)\n";
    print_footer(sections);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {  // the one version string (twip/version.hpp)
    std::cout << "twip " << version() << "\n";
    return 0;
  }
  const std::string command = argv[1];
  try {
    for (const Command& c : commands()) {
      if (command != c.name) continue;
      bool help = false;
      for (int i = 2; i < argc; ++i) help = help || is_help(argv[i]);
      if (help) {
        std::cout << "usage:\n" << c.usage;
        print_footer(c.sections);
        return 0;
      }
      auto [args, quiet] = without_quiet(argc, argv);
      std::ostream dropped(nullptr);  // --quiet: writes to it go nowhere
      return c.run(static_cast<int>(args.size()) - 1, args.data(), quiet ? dropped : std::cerr);
    }
    throw input_error("command line", "command", shorten_for_message(command),
                      "unknown command (twip --help)");
  } catch (const InputError& e) {
    std::cerr << "twip: error: " << message_line(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "twip: internal error: " << message_line(e.what()) << "\n";
    return 1;
  }
}
