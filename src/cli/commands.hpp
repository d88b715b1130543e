#pragma once
/// @file The sub-commands of the `twip` CLI, one file each (main.cpp dispatches).
///
/// Each takes main's argc/argv (argv[1] is the sub-command word; main has removed --quiet) and
/// `info`, where progress and status messages go (std::cerr, or a stream that drops them
/// under --quiet: a stream without buffer, false as a bool, which tells a command that runs a
/// script to silence it too; errors are thrown, and main prints them), and returns the status:
/// 0 ok, 3 (simulate) the run did not finish ok, 128 + signal (run) interrupted; bad input
/// throws twip::InputError (main prints it, exit 2).

#include <ostream>

namespace twip::cli {

int linearize_command(int argc, char** argv, std::ostream& info);  ///< linearize_command.cpp
int simulate_command(int argc, char** argv, std::ostream& info);   ///< simulate_command.cpp
int trim_command(int argc, char** argv, std::ostream& info);       ///< trim_command.cpp
int design_command(int argc, char** argv, std::ostream& info);     ///< design_command.cpp
int run_command(int argc, char** argv, std::ostream& info);        ///< run_command.cpp
int merge_command(int argc, char** argv, std::ostream& info);      ///< run_command.cpp
int margins_command(int argc, char** argv, std::ostream& info);    ///< margins_command.cpp
int roa_command(int argc, char** argv, std::ostream& info);        ///< roa_command.cpp
int robustness_command(int argc, char** argv, std::ostream& info); ///< robustness_command.cpp
/// `twip animate TRAJ.csv [TRAJ2.csv] -o OUT.gif ...` (animate_command.cpp): 2 when the
/// script refused its input (it printed the message), 1 an internal error.
int animate_command(int argc, char** argv, std::ostream& info);
/// `twip export --format urdf|mjcf --params FILE -o OUT` (export_command.cpp).
int export_command(int argc, char** argv, std::ostream& info);
/// `twip view TRAJ.csv [TRAJ2.csv ...] -o VIEW.html` (view_command.cpp, docs/viewer.md).
int view_command(int argc, char** argv, std::ostream& info);

/// `twip identify --model M --log L.csv --fit k,k` (identify_command.cpp).
int identify_command(int argc, char** argv, std::ostream& info);
/// `twip compare LOG.csv --model M [--controller ...]` (compare_command.cpp).
int compare_command(int argc, char** argv, std::ostream& info);
}  // namespace twip::cli
