#pragma once
/// @file Sub-commands of the `twip` CLI implemented outside main.cpp.

/// `twip animate TRAJ.csv [TRAJ2.csv] -o OUT.gif ...` (src/cli/animate_command.cpp).
/// argv[1] is "animate". Returns the exit status: 0 ok, 2 bad input, 1 internal error;
/// throws twip::InputError for bad command-line input.
int animate_command(int argc, char** argv);
