// `twip export`: the robot as URDF or MJCF (twip/io/robot_description.hpp).
#include <algorithm>

#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/atomic_file.hpp"
#include "twip/io/robot_description.hpp"

namespace twip::cli {

int export_command(int argc, char** argv, std::ostream& info) {
  const Args a = parse_command(argc, argv, "export");
  require_no_positional(a);
  const std::vector<std::string>& formats = robot_description_formats();
  const std::string format = a.get("--format");
  if (std::find(formats.begin(), formats.end(), format) == formats.end())
    throw input_error("command line", "--format", shorten_for_message(format),
                      a.has("--format") ? "expected " + one_of(formats) : "required: " + one_of(formats));
  if (a.get("-o").empty()) throw input_error("command line", "-o", "", "required: the output file");
  require_distinct_output(a.get("-o"), {{"--params", a.get("--params")}});
  const RobotParams robot = robot_from(a);
  if (format == "mjcf" && !(robot.wheel_inertia > 0))  // the mujoco model's precondition
    throw input_error("command line", "wheel_inertia", format_number(robot.wheel_inertia),
                      "must be > 0 for MJCF (MuJoCo needs a positive wheel inertia)");
  write_file_atomically(a.get("-o"), robot_description(robot, format));
  info << "twip export: wrote " << a.get("-o") << " (" << format << ")\n";
  return 0;
}

}  // namespace twip::cli
