#pragma once
// Model options and plants from Python arguments, shared by linearize, trim and simulate.
#include <memory>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "twip/design/trim.hpp"
#include "twip/models/models.hpp"

namespace twip::python {

/// The plant `model` (one of model_names()) for `params` (None: the paper's robot) with
/// `options` (None: the defaults); refusals name `source`.
std::unique_ptr<Plant> plant_from(const std::string& model, const std::optional<RobotParams>& params,
                                  const std::optional<ModelOptions>& options,
                                  const std::string& source);

/// The operating point of a dict {v, heading_rate, slope} (each optional, default 0; the keys
/// of the CLI's --about), refusing other keys and non-numbers naming `source` and `key`.
OperatingPoint operating_point_from(const py::dict& about, const std::string& source,
                                    const std::string& key);

}  // namespace twip::python
