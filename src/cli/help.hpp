#pragma once
// The sub-commands (name, entry point, synopsis, what they do) and their help, printed from
// the flag declarations (command_flags.hpp): main.cpp dispatches through this table.
#include <ostream>
#include <vector>

namespace twip::cli {

struct Command {
  const char* name;
  int (*run)(int argc, char** argv, std::ostream& info);
  const char* synopsis;  ///< after "twip NAME": the positional arguments, required flags
  const char* note;      ///< what it does and prints, for --help
};

/// Every sub-command, in help order.
const std::vector<Command>& commands();

/// `twip --help`: every command's synopsis and note, then the footer.
void print_usage(std::ostream& out);
/// `twip COMMAND --help`: its synopsis, note, own flags, the sections of the flag groups it
/// takes (model options, the controller kinds' flags), the footer.
void print_command_help(const Command& command, std::ostream& out);

}  // namespace twip::cli
