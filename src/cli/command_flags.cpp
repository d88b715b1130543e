// Every command's own flags (command_flags.hpp), one table.
#include "command_flags.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/format.hpp"
#include "twip/models/models.hpp"

namespace twip::cli {
namespace {

// Flags several commands take, each declared once.
Flag model_flag() { return {"--model", "NAME", "the model: " + one_of(model_names()) + " (required)"}; }
/// The excitation a run adds (simulate) or a log was run with (compare replays it).
const Flag kExcitation{"--excitation", "TYPE:amplitude=A,...",
                       "prbs or multisine added to the command (keys of scenario.excitation)"};
const Flag kParams{"--params", "FILE", "robot parameter file (default: the paper's robot, models/paper.yaml)"};
const Flag kSet{"--set", "KEY=VALUE", "a robot parameter (chassis_mass=1.5 or robot.chassis_mass=1.5)", true};
const Flag kAbout{"--about", "v=..,heading_rate=..,slope=..",
                  "about the trim of this steady motion (each key optional, default 0)"};
const Flag kJson{"--json", "", "compact JSON on one line (default: indented)"};
const Flag kFormat{"--format", "json|npz|mat", "output format (default json); npz and mat need -o"};
const Flag kArrayOut{"-o", "FILE", "write the output here (atomically) instead of stdout"};
const Flag kLogImuHeight{"--log-imu-height", "M", "the IMU's height above the axle, m: needed for a log's accel_* columns"};
const Flag kDelay{"--delay", "D", "extra measurement delay of the sampled loop, s (at most 100 control periods)"};

/// The commands that read a robot's logs: identify, compare (docs/identification.md).
void add_log_commands(std::map<std::string, CommandFlags>& t) {
  t["identify"] = {{model_flag(), kParams, kSet,
                    {"--log", "LOG.csv", "a log to fit (docs/identification.md)", true},
                    {"--validate", "LOG.csv", "a held-out log: its prediction NRMSE is reported", true},
                    {"--fit", "KEY,KEY,...", "the robot-file keys to estimate (required)"},
                    {"--predictor", "auto|one-step|kalman",
                     "one-step from a logged state, or the Kalman predictor's innovations (default auto: "
                     "one-step when the log has v, pitch, pitch_rate and heading_rate)"},
                    kLogImuHeight,
                    {"-o", "FITTED.yaml", "write the fitted robot file (atomically)"},
                    {"--json", "", "the result as JSON on one line"}},
                   kModelOptionFlags};
  t["compare"] = {{model_flag(), kParams, kSet,
                   {kExcitation.name, kExcitation.value,
                    "the log's excitation, replayed on the model (the same keys and seed: the same signal)"},
                   kLogImuHeight,
                   {"-o", "OUT.csv", "measured and simulated columns side by side (atomically)"},
                   {"--plot", "FILE.png", "measured vs simulated per channel with its NRMSE as a PNG; FILE.png.json beside it"},
                   {"--json", "", "the NRMSE per channel as JSON on one line"}},
                  kModelOptionFlags | kControllerFlags};
}

/// The region-of-attraction and robustness commands (twip/analysis/region_of_attraction.hpp,
/// robust_stability.hpp).
void add_analysis_commands(std::map<std::string, CommandFlags>& t) {
  t["roa"] = {{model_flag(), kParams, kSet,
               {"--ray", "KEY=VALUE,...", "a ray of initial states a*(direction by state name) (default: pitch; pitch,pitch_rate = 1,-3; v; pitch,v = 1,-2)", true},
               {"--slice", "X,Y", "a 2-D recovery map over two states (pitch,pitch_rate), boundary traced by rays"},
               {"--slice-box", "XMIN,XMAX,YMIN,YMAX", "the map's ranges (default: per state, pitch +-0.3 rad, pitch_rate +-3 rad/s, v +-2 m/s ...)"},
               {"--slice-grid", "N", "N x N initial states in the map (default 21)"},
               {"--slice-rays", "N", "boundary rays of the map at equal angles (default 16)"},
               {"--box", "KEY=HALF,...", "Monte-Carlo volume inside the box |x_i| <= HALF_i (states not named are 0)"},
               {"--samples", "N", "Monte-Carlo samples (default 200)"},
               {"--seed", "S", "Monte-Carlo seed (default 1)"},
               {"--settle", "pitch=..,pitch_rate=..,v=..,heading_rate=..", "recovered: |state| at the end within these (default 1e-3 rad, 1e-2 rad/s, 1e-2 m/s, 1e-2 rad/s)"},
               {"--duration", "T", "each run's length, s (default 10)"},
               {"--stop-pitch", "RAD", "the fall limit: past it a run failed (default 1.2)"},
               {"--tolerance", "REL", "relative bisection tolerance of the ray limits (default 1e-3)"},
               {"--jobs", "N", "threads (default: the CPUs this process may use); same results for any N"},
               {"--certify", "", "also the certified inner estimate: the largest Lyapunov level set proven (exact; lqr, pp, gains; continuous, or sampled with --control-dt: the hold enclosed)"},
               {"--certify-level", "C", "test this level of V = x^T P x only (implies --certify; P from --certify-scale or the first default scaling)"},
               {"--certify-scale", "s=..,v=..,pitch=..,pitch_rate=..", "typical magnitudes for Q = diag(1/scale^2) of the Lyapunov equation (default: four built-in scalings, the best kept)"},
               {"--certify-boxes", "N", "branch-and-bound budget per level tested (default 20000)"},
               {"--certify-shells", "N", "radial shells of the mean-value form per box (default 16)"},
               {"--plot", "FILE.png", "the --slice recovery map with its sampled boundary (and a certified ellipse when the output has one) as a PNG; FILE.png.json beside it"},
               kJson},
              kModelOptionFlags | kControllerFlags};
  t["robustness"] = {{model_flag(), kParams, kSet,
                      {"--vary", "KEY=±X%,KEY=±X,KEY=LO..HI", "the box of robot parameters (robot parameter keys; required)"},
                      {"--max-boxes", "N", "branch-and-bound budget of the lower bound (default 400000)"},
                      {"--plot", "FILE.png", "the parameter box (1 or 2 parameters) over the loop's rate map with the certified box and the destabilising point, as a PNG; FILE.png.json beside it"},
                      kJson},
                     kModelOptionFlags | kControllerFlags};
}

std::map<std::string, CommandFlags> make_table() {
  std::map<std::string, CommandFlags> t;
  t["trim"] = {{model_flag(), kParams, kSet,
                {"--v", "V", "speed of the steady motion, m/s (default 0)"},
                {"--heading-rate", "W", "heading rate, rad/s (default 0)"},
                {"--slope", "A", "straight uphill on a slope of A rad (default 0)"}, kJson},
               kModelOptionFlags};
  t["linearize"] = {{model_flag(), kParams, kSet, kAbout, kFormat, kArrayOut, kJson}, kModelOptionFlags};
  t["design"] = {{model_flag(), kParams, kSet, kAbout, kDelay, kFormat, kArrayOut, kJson},
                 kModelOptionFlags | kControllerFlags};
  t["simulate"] = {
      {model_flag(), kParams, kSet,
       {"--x0", "s=..,v=..,pitch=..,pitch_rate=..,heading=..,heading_rate=..", "initial state by name (default 0)"},
       {"--voltage-offset", "R=V,L=V,from=T", "volts added to each motor's command from t = from"},
       {"--duration", "T", "simulated time, s (default 10)"},
       {"--stop-pitch", "RAD", "beyond this tilt the robot fell: the run stops (default 1.2)"},
       {"--sample-dt", "DT", "output sample period, s (default 0.01)"},
       kExcitation,
       {"--about", "v=V,heading_rate=W,slope=A",
        "u = u_trim - K (y - y_ref) designed at that trim, s_ref = V t, heading_ref = W t, on slope A"},
       {"-o", "OUT.csv", "the trajectory (required); OUT.csv.json beside it says what it is"}},
      kModelOptionFlags | kControllerFlags};
  t["run"] = {{{"-o", "DIR", "the output folder (default results/<name>)"},
               {"--set", "KEY=VALUE", "any key path of the file, set before it is read", true},
               {"--jobs", "N", "threads (default: the CPUs this process may use); same results for any N"},
               {"--shard", "I/N", "only shard I of N, for job arrays"},
               {"--run", "INDEX", "only that run's group, trajectories saved"},
               {"--dump", "", "print the resolved experiment as JSON and exit"},
               {"--no-report", "", "no figures or report.md"},
               {"--resume", "", "run only the runs an interrupted run of the same folder lacks"}}};
  t["margins"] = {{model_flag(), kParams, kSet, kAbout, kDelay,
                   {"--bode", "FILE.csv", "write the loops' frequency responses"}, kJson},
                  kModelOptionFlags | kControllerFlags};
  add_analysis_commands(t);
  add_log_commands(t);
  t["merge"] = {{{"-o", "OUT", "the merged folder (required)"}}};
  t["animate"] = {{kParams,
                   {"--labels", "A,B", "labels of the two trajectories"},
                   {"--fps", "N", "frames per second (default 25)"},
                   {"--speed", "X", "playback speed (default 1)"},
                   {"--max-frames", "N", "at most this many frames (default 400)"},
                   {"-o", "OUT.gif", "the animation (required)"}}};
  t["view"] = {{{"-o", "VIEW.html", "the viewer page (required), one self-contained file"}}};
  t["export"] = {{{"--format", "urdf|mjcf", "the description format (required)"}, kParams, kSet,
                  {"-o", "OUT", "the file written (required)"}}};
  return t;
}

}  // namespace

const CommandFlags& command_flags(const std::string& command) {
  static const std::map<std::string, CommandFlags> table = make_table();
  const auto it = table.find(command);
  if (it == table.end()) throw std::logic_error("no flags declared for command " + command);
  return it->second;
}

Args parse_command(int argc, char** argv, const std::string& command) {
  const CommandFlags& flags = command_flags(command);
  std::vector<std::string> valued, switches, repeatable;
  for (const Flag& f : flags.own) {
    (f.value.empty() ? switches : valued).push_back(f.name);
    if (f.repeatable) repeatable.push_back(f.name);
  }
  if (flags.groups & kModelOptionFlags)
    for (const std::string& flag : model_option_flags()) valued.push_back(flag);
  if (flags.groups & kControllerFlags)
    for (const std::string& flag : controller_flags()) valued.push_back(flag);
  return parse_args(argc, argv, valued, switches, repeatable);
}

std::string own_flags_help(const CommandFlags& flags) {
  constexpr size_t kColumn = 24;  // where the help text starts when the flag is short
  std::string help;
  for (const Flag& f : flags.own) {
    std::string head = "  " + f.name + (f.value.empty() ? "" : " " + f.value);
    head += head.size() < kColumn ? std::string(kColumn - head.size(), ' ') : "\n" + std::string(kColumn, ' ');
    help += head + f.doc + (f.repeatable ? ", repeatable" : "") + "\n";
  }
  return help;
}

}  // namespace twip::cli
