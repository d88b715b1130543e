#pragma once
// A controller kind: one row of controller_kinds(), made in the kind's own file.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../schema.hpp"
#include "twip/controllers/controller.hpp"
#include "twip/controllers/lqi.hpp"
#include "twip/experiment/controller_kinds.hpp"
#include "twip/experiment/controller_spec.hpp"

namespace twip {

struct ControllerKind {
  std::string name;     ///< the `type:` of an experiment file
  std::string doc;      ///< one line for docs/experiment_files.md
  std::string example;  ///< an experiment-file entry, tested by test_controller_kinds.cpp
  std::shared_ptr<const ControllerKindOptions> defaults;
  std::vector<std::string> keys;  ///< the kind's own keys, in declaration order
  /// The kind's keys of a controller entry (a mapping) into options.
  std::function<void(const yaml::Field&, ControllerKindOptions&)> read;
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
  /// Options of the kind that sweeps may set (`controller.<name>`), checked by `validate`.
  std::function<double*(ControllerKindOptions&, const std::string&)> parameter;
  std::function<void(const ControllerSpec&, const std::string& source)> validate;
  // ---- command line
  std::string flag_form;           ///< how --controller spells it ("pp", "gains:FILE")
  std::vector<std::string> flags;  ///< the kind's own flags ("--boundary-layer")
  /// `argument`: the text after "name:" (gains:FILE), else "".
  std::function<void(const std::string& argument, const CommandLineFlags&, ControllerSpec&)>
      read_flags;
  std::function<double(const CommandLineFlags&)> default_control_dt;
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
  for (const auto& key : keys) kind.keys.push_back(key.name);
  kind.read = [keys](const yaml::Field& f, ControllerKindOptions& options) {
    schema::read(f, keys, dynamic_cast<Options&>(options));
  };
  kind.write = [keys](const ControllerKindOptions& options, nlohmann::json& out) {
    schema::write(keys, dynamic_cast<const Options&>(options), out);
  };
  kind.doc_rows = schema::doc_rows(keys);
  kind.flag_form = kind.name;
  return kind;
}

/// Every kind, in the order messages list them.
const std::vector<ControllerKind>& controller_kinds();
/// nullptr when no kind has that name.
const ControllerKind* find_controller_kind(const std::string& name);


/// "unknown controller; expected none, pp, pismc, lqr or gains" (key `type`).
[[noreturn]] void unknown_controller_kind(const ControllerSpec& spec, const std::string& source);

/// `source: <key path>.key: ...` prefix of a spec's messages.
std::string key_of(const ControllerSpec& spec, const std::string& key);

/// The element `name` designates in one of `lists` ("Q[3]" => &Q[3] of the list named "Q"),
/// or nullptr when no list has that name or the index is out of range.
double* indexed_option(const std::string& name,
                       const std::vector<std::pair<std::string, std::vector<double>*>>& lists);
/// The sweep parameters of pole placement: poles[i], balance_poles[i], heading_poles[i].
double* pole_placement_parameter(PolePlacementOptions& o, const std::string& name);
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
