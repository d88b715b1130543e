// The controller-kind table: one row per kind, each made in its own file of this folder.
#include "kind.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {

ControllerKind none_kind();            // none.cpp
ControllerKind pole_placement_kind();  // pole_placement.cpp
ControllerKind pismc_kind();           // pismc.cpp
ControllerKind lqr_kind();             // lqr.cpp
ControllerKind gains_kind();           // gains.cpp
ControllerKind lqg_kind();             // lqg.cpp
ControllerKind lqi_kind();             // lqi.cpp
ControllerKind complementary_kind();   // complementary.cpp

const std::vector<ControllerKind>& controller_kinds() {
  static const std::vector<ControllerKind> kinds{none_kind(), pole_placement_kind(), pismc_kind(),
                                                 lqr_kind(), gains_kind(), lqg_kind(),
                                                 lqi_kind(), complementary_kind()};
  return kinds;
}

const ControllerKind* find_controller_kind(const std::string& name) {
  for (const ControllerKind& kind : controller_kinds())
    if (kind.name == name) return &kind;
  return nullptr;
}

std::vector<std::string> controller_kind_names() {
  std::vector<std::string> names;
  for (const ControllerKind& kind : controller_kinds()) names.push_back(kind.name);
  return names;
}

std::string key_of(const ControllerSpec& spec, const std::string& key) {
  return spec.key_path.empty() ? key : spec.key_path + "." + key;
}

std::vector<std::string> controller_kind_flag_forms() {
  std::vector<std::string> forms;
  for (const ControllerKind& kind : controller_kinds()) forms.push_back(kind.flag_form);
  return forms;
}

void unknown_controller_kind(const ControllerSpec& spec, const std::string& source) {
  throw input_error(source, key_of(spec, "type"), spec.type,
                    "unknown controller; expected " + one_of(controller_kind_flag_forms()));
}

}  // namespace twip
