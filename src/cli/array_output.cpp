#include "array_output.hpp"

#include <algorithm>
#include <iostream>

#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/array_file.hpp"
#include "twip/io/atomic_file.hpp"

namespace twip::cli {

void check_array_output(const Args& a) {
  const std::vector<std::string>& formats = array_file_formats();
  const std::string format = a.get("--format", "json");
  if (std::find(formats.begin(), formats.end(), format) == formats.end())
    throw input_error("command line", "--format", shorten_for_message(format),
                      "expected " + one_of(formats));
  if (format != "json" && !a.has("-o"))
    throw input_error("command line", "--format", format, "needs -o FILE (a binary file)");
  if (a.has("-o") && a.get("-o").empty())
    throw input_error("command line", "-o", "", "the output path must not be empty");
  if (a.has("-o")) require_distinct_output(a.get("-o"), {{"--params", a.get("--params")}});
}

void write_array_output(const Args& a, const nlohmann::json& out) {
  const std::string format = a.get("--format", "json");
  const std::string text = out.dump(a.has("--json") ? -1 : 2) + "\n";
  if (format == "npz") write_npz(arrays_from_json(out), a.get("-o"));
  else if (format == "mat") write_mat(arrays_from_json(out), a.get("-o"));
  else if (a.has("-o")) write_file_atomically(a.get("-o"), text);
  else std::cout << text;
}

}  // namespace twip::cli
