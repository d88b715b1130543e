// `twip view TRAJ.csv [TRAJ2.csv ...] -o VIEW.html`: the viewer page (twip/io/viewer_page.hpp,
// docs/viewer.md) of one or more trajectories, each read with its sidecar TRAJ.csv.json.
#include <filesystem>

#include "args.hpp"
#include "command_flags.hpp"
#include "commands.hpp"
#include "twip/errors.hpp"
#include "twip/io/results.hpp"
#include "twip/io/viewer_page.hpp"

namespace twip::cli {

int view_command(int argc, char** argv, std::ostream& info) {
  const Args a = parse_command(argc, argv, "view");
  const std::string out = a.get("-o");
  if (a.positional.empty() || a.positional.size() > kMaxViewerTrajectories)
    throw input_error(
        "command line", "trajectories", std::to_string(a.positional.size()) + " given",
        "give 1 to " + std::to_string(kMaxViewerTrajectories) + " trajectory CSV files");
  if (out.empty()) throw input_error("command line", "-o", "", "the output HTML file is required");
  check_viewer_output(out, "command line", "-o");
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const std::string& in : a.positional) {
    inputs.emplace_back("trajectory", in);
    inputs.emplace_back("sidecar", trajectory_sidecar_path(in));
  }
  require_distinct_output(out, inputs);
  write_viewer_page(a.positional, out);
  info << "twip view: wrote " << out << " (" << a.positional.size() << " trajectories, "
       << std::filesystem::file_size(out) << " bytes)\n";
  return 0;
}

}  // namespace twip::cli
