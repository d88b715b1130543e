// Controller kind "gains": state feedback with a gain K read from a JSON file.
#include <filesystem>

#include "kind.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/errors.hpp"

namespace twip {
namespace {

/// The path is relative to the experiment file; the file is read now so a bad one is refused
/// at load, naming the key.
schema::Key<GainFileOptions> file_key() {
  schema::Key<GainFileOptions> key = schema::text<GainFileOptions>(
      "gains", &GainFileOptions::file,
      "path of {\"K\": [[6 numbers], [6 numbers]]} relative to the experiment file");
  key.required = true;
  key.read = [](const schema::Field& f, GainFileOptions& o) {
    o.file = (std::filesystem::path(f.file).parent_path() / f.string()).string();
    try {
      read_gain_file(o.file);
    } catch (const InputError& error) {
      f.fail(std::string("cannot use the gain file: ") + error.what());
    }
  };
  return key;
}

}  // namespace

ControllerKind gains_kind() {
  ControllerKind kind = make_kind<GainFileOptions>(
      "gains", "state feedback u = -K e with K from a file", "{name: g, type: gains, gains: K.json}",
      {file_key()});
  kind.design_gain = [](const ControllerSpec& spec, const LinearModel&, const std::string&) {
    return read_gain_file(spec.kind<GainFileOptions>().file);
  };
  kind.build = [](const ControllerSpec& spec, const GainMatrix& K, const LinearModel&,
                  const std::string&) -> std::unique_ptr<Controller> {
    return std::make_unique<StateFeedback>(spec.label, K, spec.options);
  };
  kind.flag_form = "gains:FILE";
  kind.argument_key = "gains";
  return kind;
}

}  // namespace twip
