#include "twip/models/contact.hpp"

#include <algorithm>
#include <cmath>

namespace twip {

std::optional<double> friction_required(const ContactForces& f) {
  if (!(f.normal_R_N > 0.0) || !(f.normal_L_N > 0.0)) return std::nullopt;
  return std::max({std::abs(f.long_R_N) / f.normal_R_N, std::abs(f.long_L_N) / f.normal_L_N,
                   std::abs(f.lateral_N) / (f.normal_R_N + f.normal_L_N)});
}

}  // namespace twip
