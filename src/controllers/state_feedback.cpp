#include "twip/controllers/state_feedback.hpp"

namespace twip {

StateFeedback::StateFeedback(std::string label, const GainMatrix& K, ControllerOptions options)
    : Controller(std::move(options)), label_(std::move(label)), K_(K) {}

Input StateFeedback::law(double, const State& error, const Eigen::VectorXd&) const {
  return -K_ * error;
}

}  // namespace twip
