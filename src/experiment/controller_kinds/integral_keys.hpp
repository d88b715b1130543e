#pragma once
// The integral-action keys shared by the lqi, lqg and pismc kinds: a name among a few choices
// (anti_windup) and the LQI design on an LQR weight set.
#include <string>
#include <vector>

#include "kind.hpp"
#include "twip/controllers/lqi.hpp"
#include "twip/format.hpp"

namespace twip {

/// A key whose value is one of `names` (refused otherwise, listing them).
template <class O>
schema::Key<O> choice_key(std::string name, std::string O::*member,
                          const std::vector<std::string>& names, std::string doc) {
  return {std::move(name), "", std::move(doc), false,
          [member, names](const schema::Field& f, O& o) {
            o.*member = f.string();
            for (const std::string& known : names)
              if (known == o.*member) return;
            f.fail("expected " + one_of(names));
          },
          [member](const O& o) { return nlohmann::json(o.*member); }};
}

/// "conditional", "none": the anti_windup names of lqi and lqg.
const std::vector<std::string>& anti_windup_names();

/// The LQI gain of diagonal LQR weights w and integral weight q_i on the design model.
LqiGain lqi_gain_of(const LqrWeights& w, double integral_weight, const LinearModel& model);

}  // namespace twip
