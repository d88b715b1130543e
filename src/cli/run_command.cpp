// `twip run` (an experiment file => an output folder) and `twip merge` (shard folders => one).
#include <atomic>
#include <csignal>
#include <iostream>

#include "args.hpp"
#include "command_flags.hpp"
#include "commands.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/experiment/experiment.hpp"
#include "twip/experiment/run_checks.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip::cli {
namespace {

/// Set by SIGINT/SIGTERM during `run` or `merge`: the one process-wide flag a signal handler may touch
/// (lock-free atomics are async-signal-safe). The runner polls it through RunOptions::stop.
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int signal) {
  g_signal = signal;
  g_stop.store(true);
}

/// One-shot handlers (SA_RESETHAND): if the clean stop is slow, the same signal again (a
/// second Ctrl-C) kills with the default action.
void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

/// --shard I/N into the options; --run and --shard exclude each other.
void read_shard(const Args& a, RunOptions& options) {
  const std::string text = a.get("--shard");
  const auto slash = text.find('/');
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() < 7 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (slash == std::string::npos || !digits(text.substr(0, slash)) || !digits(text.substr(slash + 1)))
    throw input_error("command line", "--shard", shorten_for_message(text), "expected I/N, e.g. 2/8");
  options.shard_index = std::stoi(text.substr(0, slash));
  options.shard_count = std::stoi(text.substr(slash + 1));
  if (options.shard_count < 1 || options.shard_index < 1 || options.shard_index > options.shard_count)
    throw input_error("command line", "--shard", shorten_for_message(text), "expected I/N with 1 <= I <= N");
  if (options.only_run >= 0)
    throw input_error("command line", "--shard", shorten_for_message(text), "--run and --shard exclude each other");
}

/// An empty -o would put the folder's files at "/experiment.json", "/runs.csv", ...
void require_output_folder(const std::string& out) { check_output_folder(out, "command line", "-o"); }

RunOptions run_options_from(const Args& a, const std::ostream& info) {
  RunOptions options;
  options.jobs = static_cast<int>(whole_number(a, "--jobs", 0, 1, kMaxJobs));
  options.only_run = whole_number(a, "--run", -1, 0, 1L << 40);
  options.progress = static_cast<bool>(info);  // false under --quiet (commands.hpp)
  options.write_report = !a.has("--no-report");
  options.resume = a.has("--resume");
  if (a.has("--shard")) read_shard(a, options);
  options.stop = &g_stop;
  return options;
}

}  // namespace

int run_command(int argc, char** argv, std::ostream& info) {
  install_stop_handlers();  // first: a signal during loading or design also ends cleanly
  const Args a = parse_command(argc, argv, "run");
  if (a.positional.size() != 1)
    throw input_error("command line", "run", std::to_string(a.positional.size()) + " files",
                      "expected exactly one experiment file");
  const RunOptions options = run_options_from(a, info);
  const Experiment e = load_experiment(a.positional[0], a.all("--set"));
  if (a.has("--dump")) {
    std::cout << dump_experiment(e);
    return 0;
  }
  const std::string out = a.get("-o", "results/" + e.name);
  require_output_folder(out);
  // Runs that fell or diverged are results of the study (recorded in the report), not a
  // failure of the command. An interruption keeps the finished runs: exit 128 + signal.
  try {
    run_experiment(e, out, info, options);
  } catch (const Interrupted& stop) {
    std::cerr << "twip: " << stop.what() << "\n";
    return 128 + (g_signal ? static_cast<int>(g_signal) : SIGINT);
  }
  return 0;
}

int merge_command(int argc, char** argv, std::ostream& info) {
  install_stop_handlers();
  const Args a = parse_command(argc, argv, "merge");
  if (!a.has("-o")) throw input_error("command line", "-o", "", "required: the merged folder");
  require_output_folder(a.get("-o"));
  if (a.positional.empty()) throw input_error("command line", "DIR", "", "give the shard folders");
  try {
    merge_shards(a.positional, a.get("-o"), info, &g_stop);
  } catch (const Interrupted& stop) {  // SIGINT/SIGTERM, or a plot script killed by one
    std::cerr << "twip: " << stop.what() << "; rerun the merge to finish\n";
    return 128 + (g_signal ? static_cast<int>(g_signal) : SIGINT);
  }
  return 0;
}

}  // namespace twip::cli
