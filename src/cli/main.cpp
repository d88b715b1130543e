// twip command line: dispatches to the sub-commands (commands.hpp). Usage: twip --help.
#include <cstring>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/models/models.hpp"

namespace {

constexpr const char* kUsage = R"(usage:
  twip linearize --model NAME [--params FILE] [--set k=v ...] --json
  twip simulate --model NAME [--params FILE] [--set k=v ...]
                [--x0 s=..,v=..,pitch=..,pitch_rate=..,heading=..,heading_rate=..]
                [--controller none|pp|pismc|lqr|gains:FILE] [--design-model NAME]
                [--voltage-offset R=V,L=V,from=T] [--duration T] [--stop-pitch RAD]
                [--control-dt DT] [--sample-dt DT] [--saturation V] [--boundary-layer PHI]
                [--accuracy TOL] [--integrator NAME] -o OUT.csv
                (pismc without --boundary-layer defaults to --control-dt 0.001)
  twip run EXPERIMENT.yaml [-o DIR] [--set k=v ...] [--jobs N] [--shard I/N] [--run INDEX]
           [--dump] [--quiet] [--no-report] [--resume]
           (--jobs: threads, default all cores, same results for any N; --shard: only shard
            I of N, for job arrays; --run: only that run's group, trajectories saved;
            --dump: print the resolved experiment as JSON and exit; SIGINT/SIGTERM stop
            within a second keeping every finished run, exit 130/143, and --resume
            then runs only the missing ones)
  twip margins --model NAME --controller pp|lqr|pismc [--control-dt DT] [--delay D] --json  (--help)
  twip merge -o OUT SHARD_DIR...   (shard folders of one experiment => one run's folder)
  twip animate TRAJ.csv [TRAJ2.csv --labels A,B] [--params FILE] [--fps N] [--speed X]
               [--max-frames N] -o OUT.gif
Units: SI, radians. Exit: 0 ok, 2 bad input,
3 (simulate) the run did not finish ok: fell or diverged, its data is still written;
run records such runs in its report and exits 0. 1 internal error.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace twip;
  using namespace twip::cli;
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::cout << kUsage << "models: " << one_of(model_names()) << "\n";
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "linearize") return linearize_command(argc, argv);
    if (command == "simulate") return simulate_command(argc, argv);
    if (command == "run") return run_command(argc, argv);
    if (command == "merge") return merge_command(argc, argv);
    if (command == "margins") return margins_command(argc, argv);
    if (command == "animate") return animate_command(argc, argv);
    throw input_error("command line", "command", shorten_for_message(command),
                      "unknown command (twip --help)");
  } catch (const InputError& e) {
    std::cerr << "twip: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "twip: internal error: " << e.what() << "\n";
    return 1;
  }
}
