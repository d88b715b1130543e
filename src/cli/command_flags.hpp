#pragma once
// The flags of every command, declared once (command_flags.cpp): the name, its value's
// placeholder and one line of help. parse_command accepts exactly these and `twip COMMAND
// --help` lists them (main.cpp), so the help cannot name a flag the parser refuses or leave
// out one it takes. Two groups are declared where they are read and documented from their
// own declarations: the model options (model_flags: the experiment file's model_options keys)
// and the controller's key flags (operating_flags: the kind table).
#include <string>
#include <vector>

#include "args.hpp"

namespace twip::cli {

enum FlagGroup : unsigned {
  kNoFlagGroup = 0,
  kModelOptionFlags = 1,  ///< --accuracy, --integrator, ..., --mujoco-*
  kControllerFlags = 2,   ///< --controller KIND and a flag per controller key
};

struct Flag {
  std::string name;   ///< "--duration", "-o"
  std::string value;  ///< its value's placeholder ("T", "FILE"); "" for a switch
  std::string doc;    ///< one line for --help
  /// May be given more than once (each occurrence kept in order: robot overrides, rays, logs);
  /// any other flag given twice is refused. --help says so.
  bool repeatable = false;
};

/// A command's flags: its own, in help order, and the groups it takes.
struct CommandFlags {
  std::vector<Flag> own;
  unsigned groups = kNoFlagGroup;
};

/// The flags of sub-command `command` (trim, linearize, design, simulate, run, margins, merge,
/// animate, export); std::logic_error for another name (a command without a declaration).
const CommandFlags& command_flags(const std::string& command);

/// Parses argv[2..] against command_flags(command), its groups included (parse_args).
Args parse_command(int argc, char** argv, const std::string& command);

/// The own flags as --help lists them: "  --duration T    simulated time ...", aligned.
std::string own_flags_help(const CommandFlags& flags);

}  // namespace twip::cli
