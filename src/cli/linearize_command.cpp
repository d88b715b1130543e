// `twip linearize`: A, B of a model at upright rest, or about the trim of --about, as JSON.
#include <cmath>
#include <iostream>

#include "array_output.hpp"
#include "command_flags.hpp"
#include "commands.hpp"
#include "model_flags.hpp"
#include "operating_flags.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/io/results.hpp"

namespace twip::cli {
namespace {

/// A linearization with a non-finite entry is no result (JSON would print it as null):
/// refused like simulate refuses the same robot, naming the first such entry.
void require_finite(const LinearModel& lin, const std::string& model) {
  const auto check = [&](const Eigen::MatrixXd& m, const char* name,
                         const std::array<std::string, 2>* columns) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j)
        if (!std::isfinite(m(i, j)))
          throw input_error("command line", std::string(name) + "[" + state_names()[i] + "][" +
                                                (columns ? (*columns)[j] : state_names()[j]) + "]",
                            format_number(m(i, j)),
                            "the " + model + " linearization is not finite for this robot: the "
                            "parameters (--params, --set) are beyond what double arithmetic holds");
  };
  check(lin.A, "A", nullptr);
  check(lin.B, "B", &input_names());
}

}  // namespace

int linearize_command(int argc, char** argv, std::ostream&) {
  const Args a = parse_command(argc, argv, "linearize");
  require_no_positional(a);
  check_array_output(a);
  const std::string model = require_model(a);
  auto plant = make_plant(model, robot_from(a), model_options_from(a, {model}));
  if (!a.has("--about")) {  // upright rest: the output as it always was
    const LinearModel lin = plant->linearize();
    require_finite(lin, model);
    write_array_output(a, to_json(lin));
    return 0;
  }
  const Trim trim = trim_from(*plant, about_from(a), "--about", a.get("--about"));
  const LinearModel lin = linearize_at_trim(*plant, trim);
  require_finite(lin, model);
  nlohmann::json out = to_json(lin);
  out["coordinates"] = "deviation from the trim: x = y - trim.state, u = V - trim.input";
  out["trim"] = trim_json(trim);
  write_array_output(a, out);
  return 0;
}

}  // namespace twip::cli
