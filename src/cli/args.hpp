#pragma once
// Command-line flags of the twip sub-commands, parsed in one place: every message names the
// flag and the text as written ("command line: --jobs: 0: expected a whole number ...").
#include <map>
#include <utility>
#include <string>
#include <vector>

namespace twip::cli {

/// Flags as (name, values) after the sub-command word (argv[1]); a flag may repeat (--set).
struct Args {
  std::string command;  ///< the sub-command word (argv[1]), for messages
  std::vector<std::string> positional;
  std::multimap<std::string, std::string> flags;

  bool has(const std::string& flag) const { return flags.count(flag) > 0; }
  /// The last value given for `flag` (a repeated flag: the last one wins), else `fallback`.
  std::string get(const std::string& flag, const std::string& fallback = "") const;
  /// Every value of a repeatable flag, in command-line order.
  std::vector<std::string> all(const std::string& flag) const;
  /// The flag's value as a finite plain decimal, else `fallback` when absent.
  double number(const std::string& flag, double fallback) const;
};

/// Parses argv[2..]. `valued` flags take the next argument, `switches` none; anything else
/// starting with '-' (except "-" itself) is refused as an unknown option. A flag given twice
/// is refused (the second would silently win) unless it is one of `repeatable` (declared by
/// Flag::repeatable in command_flags.cpp), whose occurrences are all kept.
Args parse_args(int argc, char** argv, const std::vector<std::string>& valued,
                const std::vector<std::string>& switches,
                const std::vector<std::string>& repeatable = {});

/// Refuses positional arguments for commands that take none.
void require_no_positional(const Args& args);

/// "k=v,k=v" => map, keys checked against `allowed`; the flag names the messages. An empty
/// text and a key given twice are refused.
std::map<std::string, double> parse_assignments(const std::string& text, const std::string& flag,
                                                const std::vector<std::string>& allowed);

/// Refuses an output path that names one of the command's input files (`--params robot.yaml
/// -o robot.yaml` overwrote its own input): inputs are (flag, path) pairs; the same file
/// reached through another spelling, a hard link or a symlink counts too.
void require_distinct_output(const std::string& out,
                             const std::vector<std::pair<std::string, std::string>>& inputs);

/// "1,2,3" => numbers, exactly `count`, each checked by `ok` (its rule in `rule`), the
/// messages naming the flag and its text.
std::vector<double> number_list(const Args& args, const std::string& flag, size_t count,
                                bool (*ok)(double), const std::string& rule);

/// A flag's number, refused unless finite and >= 0.
double non_negative(const Args& args, const std::string& flag, double fallback);

/// A whole number flag in [min, max].
long whole_number(const Args& args, const std::string& flag, long fallback, long min, long max);

}  // namespace twip::cli
