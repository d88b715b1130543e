#include "args.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <set>
#include <stdexcept>
#include <sstream>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/input_keys.hpp"
#include "twip/models/robot_params.hpp"

namespace twip::cli {

std::string Args::get(const std::string& flag, const std::string& fallback) const {
  auto range = flags.equal_range(flag);
  if (range.first == range.second) return fallback;
  return std::prev(range.second)->second;
}

std::vector<std::string> Args::all(const std::string& flag) const {
  std::vector<std::string> values;
  for (auto [it, end] = flags.equal_range(flag); it != end; ++it) values.push_back(it->second);
  return values;
}

/// "1,2,3" => numbers, exactly `count`, each checked by `ok` (its rule in `rule`).
std::vector<double> number_list(const Args& args, const std::string& flag, size_t count,
                                bool (*ok)(double), const std::string& rule) {
  const std::string text = args.get(flag);
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(parse_number(item, flag, flag.substr(2)));
  if (values.size() != count)
    throw input_error("command line", flag, shorten_for_message(text),
                      "expected " + std::to_string(count) + " comma-separated numbers");
  for (double v : values)
    if (!ok(v)) throw input_error("command line", flag, shorten_for_message(text), rule);
  return values;
}

double Args::number(const std::string& flag, double fallback) const {
  return has(flag) ? parse_number(get(flag), flag, flag.substr(2)) : fallback;
}

namespace {

/// "unknown option; did you mean --integral-weight? (twip simulate --help)": the YAML reader's
/// suggestion (unknown_key_problem) among the command's own flags.
std::string unknown_option_problem(const std::string& arg, const std::vector<std::string>& valued,
                                   const std::vector<std::string>& switches, const char* command) {
  std::vector<std::string> known = valued;
  known.insert(known.end(), switches.begin(), switches.end());
  const std::string problem = unknown_key_problem(arg, known, kExperimentKeyRule);
  const std::string unknown_key = "unknown key";  // its first words; the rest is the suggestion
  return "unknown option" + problem.substr(unknown_key.size()) + " (twip " + command + " --help)";
}

}  // namespace

Args parse_args(int argc, char** argv, const std::vector<std::string>& valued,
                const std::vector<std::string>& switches, const std::vector<std::string>& repeatable) {
  // A flag declared twice (a kind's key named like one of the command's own flags) would have
  // two meanings: an internal error every run of the command shows.
  std::set<std::string> declared;
  for (const auto* list : {&valued, &switches})
    for (const std::string& flag : *list)
      if (!declared.insert(flag).second) throw std::logic_error("flag declared twice: " + flag);
  Args a;
  a.command = argc > 1 ? argv[1] : "";
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind('-', 0) != 0 || arg == "-") {
      a.positional.push_back(arg);
      continue;
    }
    const bool is_switch = std::find(switches.begin(), switches.end(), arg) != switches.end();
    if (!is_switch && std::find(valued.begin(), valued.end(), arg) == valued.end())
      throw input_error("command line", shorten_for_message(arg), shorten_for_message(arg),
                        unknown_option_problem(arg, valued, switches, argv[1]));
    if (!is_switch && i + 1 >= argc) throw input_error("command line", arg, "", "needs a value");
    const std::string value = is_switch ? "true" : argv[++i];
    if (a.has(arg) && std::find(repeatable.begin(), repeatable.end(), arg) == repeatable.end()) {
      std::string repeating;
      for (const std::string& flag : repeatable) repeating += (repeating.empty() ? "" : ", ") + flag;
      throw input_error("command line", arg,
                        shorten_for_message(a.get(arg)) + " then " + shorten_for_message(value),
                        "given twice; give each flag once" +
                            (repeating.empty() ? std::string() : " (only " + repeating + " repeat)"));
    }
    a.flags.emplace(arg, value);
  }
  return a;
}

void require_no_positional(const Args& args) {
  if (!args.positional.empty())
    throw input_error("command line", "argument", shorten_for_message(args.positional[0]),
                      "unexpected");
}

std::map<std::string, double> parse_assignments(const std::string& text, const std::string& flag,
                                                const std::vector<std::string>& allowed) {
  std::map<std::string, double> values;
  if (text.empty())
    throw input_error(flag, "value", "", "expected key=value pairs separated by commas");
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw input_error(flag, shorten_for_message(item), shorten_for_message(text),
                        "expected key=value pairs separated by commas");
    const std::string key = item.substr(0, eq);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& name : allowed) list += (list.empty() ? "" : ", ") + name;
      throw input_error(flag, shorten_for_message(key), shorten_for_message(item),
                        "unknown key; expected one of " + list);
    }
    if (values.count(key))
      throw input_error(flag, key, shorten_for_message(text), "given twice; give each key once");
    values[key] = parse_number(item.substr(eq + 1), flag, key);
  }
  return values;
}

void require_distinct_output(const std::string& out,
                             const std::vector<std::pair<std::string, std::string>>& inputs) {
  for (const auto& [flag, path] : inputs) {
    std::error_code ec;
    if (path.empty() || !std::filesystem::equivalent(out, path, ec)) continue;
    throw input_error("command line", "-o", shorten_for_message(out),
                      "is the " + flag + " input file; writing it would destroy the input");
  }
}

double non_negative(const Args& args, const std::string& flag, double fallback) {
  const double v = args.number(flag, fallback);
  if (!(v >= 0.0))
    throw input_error("command line", flag, shorten_for_message(args.get(flag)), "must be >= 0");
  return v;
}

long whole_number(const Args& args, const std::string& flag, long fallback, long min, long max) {
  if (!args.has(flag)) return fallback;
  const double v = args.number(flag, 0.0);
  if (v != std::floor(v) || v < min || v > max)
    throw input_error("command line", flag, shorten_for_message(args.get(flag)),
                      "expected a whole number from " + std::to_string(min) + " to " +
                          std::to_string(max));
  return static_cast<long>(v);
}

}  // namespace twip::cli
