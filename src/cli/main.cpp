// twip command line: dispatches to the sub-commands (commands.hpp). Usage: twip --help,
// twip COMMAND --help.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "help.hpp"
#include "twip/errors.hpp"
#include "twip/experiment/controller_spec.hpp"
#include "twip/format.hpp"
#include "twip/models/models.hpp"
#include "twip/version.hpp"

namespace {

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
    cli::print_usage(std::cout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {  // the one version string (twip/version.hpp)
    std::cout << "twip " << version() << "\n";
    return 0;
  }
  const std::string command = argv[1];
  try {
    for (const cli::Command& c : cli::commands()) {
      if (command != c.name) continue;
      bool help = false;
      for (int i = 2; i < argc; ++i) help = help || is_help(argv[i]);
      if (help) {
        cli::print_command_help(c, std::cout);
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
