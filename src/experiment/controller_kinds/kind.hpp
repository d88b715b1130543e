#pragma once
// A controller kind: one row of controller_kinds(), made in the kind's own file.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../file/schema.hpp"
#include "twip/controllers/controller.hpp"
#include "twip/controllers/lqi.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/controller_spec.hpp"

namespace twip {

/// A kind's sweep parameter: where its number lives in the kind's options, and its unit.
struct KindParameter {
  std::function<double*(ControllerKindOptions&)> locate;
  std::string unit;
};

struct ControllerKind {
  std::string name;     ///< the `type:` of an experiment file
  std::string doc;      ///< one line for docs/experiment_files.md
  std::string example;  ///< an experiment-file entry, tested by test_controller_kinds.cpp
  std::shared_ptr<const ControllerKindOptions> defaults;
  std::vector<std::string> keys;  ///< the kind's own keys, in declaration order
  /// The values of its choice keys (anti_windup, placement), for --help.
  std::map<std::string, std::vector<std::string>> choices;
  /// The kind's keys of a controller entry (a mapping) into options, named by their key path.
  std::function<void(const yaml::Field&, ControllerKindOptions&)> read;
  /// The same read, each key named in messages by `naming` (the command line: its flag).
  std::function<void(const yaml::Field&, ControllerKindOptions&, const schema::KeyNaming&)>
      read_named;
  /// The kind's keys into a controller's experiment.json object.
  std::function<void(const ControllerKindOptions&, nlohmann::json&)> write;
  /// Markdown rows of the kind's keys (key, default, unit, meaning).
  std::string doc_rows;
  /// Precondition: options valid (checked where read). May run SLICOT.
  std::function<GainMatrix(const ControllerSpec&, const LinearModel&, const std::string&)>
      design_gain;
  std::function<std::unique_ptr<Controller>(const ControllerSpec&, const GainMatrix&,
                                            const LinearModel&, const std::string&)>
      build;
  /// What the kind designs besides K, for `twip design` (LQI's integral gain, the Kalman
  /// filter, the complementary filter's constants), from the controller `build` made (a
  /// wrapper already looked through); unset = nothing besides K.
  std::function<nlohmann::json(const Controller&)> design_json;
  /// A sweep parameter `controller.<name>` of the kind ("eta", "Q[3]"), resolved once from
  /// the keys' declaration (schema::resolve_parameter: the key's slot and unit); empty when
  /// the kind has none of that name. Values are checked by `validate`.
  std::function<std::optional<KindParameter>(const std::string& name)> parameter;
  /// The names `parameter` resolves, for the key reference: "eta", "Q[i]" (a list key).
  std::vector<std::string> parameter_names;
  std::function<void(const ControllerSpec&, const std::string& source)> validate;
  // ---- command line: every key is the flag as_flag(key) (controller_key_flags())
  std::string flag_form;     ///< how --controller spells it ("pp", "gains:FILE")
  std::string argument_key;  ///< the key the text after "name:" sets (gains:FILE: "gains")
  /// control_dt when the command line gives none, from the kind's keys it gives (`keys`).
  std::function<double(const yaml::Field& keys)> default_control_dt;
};

/// The row of a kind whose options type is Options and whose keys are `keys`: read, write and
/// docs come from the keys; the caller sets design_gain, build and the optional members.
template <class Options>
ControllerKind make_kind(std::string name, std::string doc, std::string example,
                         const schema::Section<Options>& keys) {
  ControllerKind kind;
  kind.name = std::move(name);
  kind.doc = std::move(doc);
  kind.example = std::move(example);
  kind.defaults = std::make_shared<const Options>();
  for (const auto& key : keys) {
    kind.keys.push_back(key.name);
    if (!key.choices.empty()) kind.choices[key.name] = key.choices;
    Options probe{};
    if (key.slot && key.slot(probe, -1)) kind.parameter_names.push_back(key.name);
    else if (key.slot && key.slot(probe, 0)) kind.parameter_names.push_back(key.name + "[i]");
  }
  kind.read_named = [keys](const yaml::Field& f, ControllerKindOptions& options,
                           const schema::KeyNaming& naming) {
    schema::read(f, keys, dynamic_cast<Options&>(options), naming);
  };
  kind.read = [keys](const yaml::Field& f, ControllerKindOptions& options) {
    schema::read(f, keys, dynamic_cast<Options&>(options));
  };
  kind.write = [keys](const ControllerKindOptions& options, nlohmann::json& out) {
    schema::write(keys, dynamic_cast<const Options&>(options), out);
  };
  kind.doc_rows = schema::doc_rows(keys);
  kind.parameter = [keys](const std::string& name) -> std::optional<KindParameter> {
    const auto p = schema::resolve_parameter(keys, name);
    if (!p) return std::nullopt;
    return KindParameter{[locate = p->locate](ControllerKindOptions& o) {
                           return locate(dynamic_cast<Options&>(o));
                         },
                         p->unit};
  };
  kind.flag_form = kind.name;
  return kind;
}

/// Every kind, in the order messages list them.
const std::vector<ControllerKind>& controller_kinds();
/// nullptr when no kind has that name.
const ControllerKind* find_controller_kind(const std::string& name);


/// A command-line value (a flag's, or --set's after '='), parsed as the YAML value of its key:
/// "1000", "[1, 2]", "{pitch: 0.1}"; a list may drop its brackets ("1,2,3" is [1, 2, 3]).
/// Throws InputError(source, key, text, ...) for malformed YAML.
YAML::Node command_line_value(const std::string& text, const std::string& source,
                              const std::string& key);

/// "unknown controller; expected none, pp, ... or complementary" (key `type`; every kind).
[[noreturn]] void unknown_controller_kind(const ControllerSpec& spec, const std::string& source);

/// `source: <key path>.key: ...` prefix of a spec's messages.
std::string key_of(const ControllerSpec& spec, const std::string& key);

/// Throws InputError (source, the spec's key) unless every pole of `o` is finite and negative.
void validate_pole_placement(const PolePlacementOptions& o, const ControllerSpec& spec,
                             const std::string& source);

/// The pole-placement gain shared by pp and pismc (throws InputError for impossible poles).
GainMatrix place_poles(const PolePlacementOptions& o, const ControllerSpec& spec,
                       const LinearModel& design, const std::string& source);
/// The LQR weight keys Q, R (lqr.cpp), shared by lqr and the kinds built on an LQR gain.
schema::Section<LqrWeights> lqr_weight_keys();
/// The continuous LQR gain of diagonal weights w on the design model (lqr.cpp).
GainMatrix lqr_gain(const LqrWeights& w, const LinearModel& design);
/// Throws InputError (source, the spec's Q[i] / R[i]) for a negative or non-finite weight.
void validate_lqr_weights(const LqrWeights& w, const ControllerSpec& spec,
                          const std::string& source);
/// The pole-placement keys shared by pp and pismc.
schema::Section<PolePlacementOptions> pole_placement_keys();

}  // namespace twip
