#pragma once
/// @file The sub-commands of the `twip` CLI, one file each (main.cpp dispatches).
///
/// Each takes main's argc/argv (argv[1] is the sub-command word) and returns the exit status:
/// 0 ok, 3 (simulate) the run did not finish ok, 128 + signal (run) interrupted; bad input
/// throws twip::InputError (main prints it, exit 2).

namespace twip::cli {

int linearize_command(int argc, char** argv);  ///< linearize_command.cpp
int simulate_command(int argc, char** argv);   ///< simulate_command.cpp
int trim_command(int argc, char** argv);       ///< trim_command.cpp
int design_command(int argc, char** argv);     ///< design_command.cpp
int run_command(int argc, char** argv);        ///< run_command.cpp
int merge_command(int argc, char** argv);      ///< run_command.cpp
int margins_command(int argc, char** argv);    ///< margins_command.cpp
/// `twip animate TRAJ.csv [TRAJ2.csv] -o OUT.gif ...` (animate_command.cpp): 2 when the
/// script refused its input (it printed the message), 1 an internal error.
int animate_command(int argc, char** argv);

}  // namespace twip::cli
