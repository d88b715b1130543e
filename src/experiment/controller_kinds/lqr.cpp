// Controller kind "lqr": state feedback from the continuous LQR with diagonal weights.
#include <stdexcept>

#include <Eigen/Dense>

#include "kind.hpp"
#include "twip/controllers/state_feedback.hpp"
#include "twip/design/control_design.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"

namespace twip {
namespace {

/// A list of `count` weights, each checked where it is read (the file's position in messages).
schema::Key<LqrWeights> weights(const std::string& name, std::vector<double> LqrWeights::*member,
                                size_t count, bool positive, const std::string& doc) {
  schema::Key<LqrWeights> key = schema::numbers<LqrWeights>(name, member, count, "", doc);
  const auto read_list = key.read;
  key.read = [read_list, member, positive](const schema::Field& f, LqrWeights& w) {
    read_list(f, w);
    for (size_t i = 0; i < (w.*member).size(); ++i) {
      const double v = (w.*member)[i];
      if (positive && !(v > 0)) f.item(i).fail("LQR input weights must be > 0");
      if (!positive && !(v >= 0)) f.item(i).fail("LQR state weights must be >= 0");
    }
  };
  return key;
}

}  // namespace

schema::Section<LqrWeights> lqr_weight_keys() {
  return {weights("Q", &LqrWeights::Q, 6, false,
                  "diagonal state weights (canonical state order), >= 0; default Bryson's rule"),
          weights("R", &LqrWeights::R, 2, true, "diagonal input weights (V_R, V_L), > 0")};
}

GainMatrix lqr_gain(const LqrWeights& w, const LinearModel& design) {
  // Precondition: the weights were checked where they were read (file position in messages);
  // only their count is guarded here, as the maps below would read past a short list.
  if (w.Q.size() != 6 || w.R.size() != 2)
    throw std::invalid_argument("lqr: Q needs 6 and R 2 diagonal weights");
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(w.Q.data(), 6);
  const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(w.R.data(), 2);
  return GainMatrix(
      lqr(design.A, design.B, q.asDiagonal().toDenseMatrix(), r.asDiagonal().toDenseMatrix()).K);
}

void validate_lqr_weights(const LqrWeights& w, const ControllerSpec& spec,
                          const std::string& source) {
  for (size_t i = 0; i < w.Q.size(); ++i)
    if (!(w.Q[i] >= 0.0) || !std::isfinite(w.Q[i]))
      throw input_error(source, key_of(spec, "Q[" + std::to_string(i) + "]"),
                        format_number(w.Q[i]), "LQR state weights must be >= 0");
  for (size_t i = 0; i < w.R.size(); ++i)
    if (!(w.R[i] > 0.0) || !std::isfinite(w.R[i]))
      throw input_error(source, key_of(spec, "R[" + std::to_string(i) + "]"),
                        format_number(w.R[i]), "LQR input weights must be > 0");
}

ControllerKind lqr_kind() {
  ControllerKind kind = make_kind<LqrWeights>(
      "lqr", "state feedback u = -K e with K from the continuous LQR (diagonal Q, R)",
      "{name: lqr, type: lqr, Q: [400, 4, 100, 1, 100, 1], R: [0.0069444444444444, "
      "0.0069444444444444]}",
      lqr_weight_keys());
  kind.design_gain = [](const ControllerSpec& spec, const LinearModel& design,
                        const std::string&) { return lqr_gain(spec.kind<LqrWeights>(), design); };
  kind.build = [](const ControllerSpec& spec, const GainMatrix& K, const LinearModel&,
                  const std::string&) -> std::unique_ptr<Controller> {
    return std::make_unique<StateFeedback>(spec.label, K, spec.options);
  };

  kind.validate = [](const ControllerSpec& spec, const std::string& source) {
    validate_lqr_weights(spec.kind<LqrWeights>(), spec, source);
  };
  return kind;
}

}  // namespace twip
