#pragma once
// The paper robot's saturated loop on exact, shared by the certificate tests
// (test_roa_certificate.cpp: continuous; test_roa_sampled.cpp: sampled).
#include <string>

#include "twip/analysis/region_of_attraction.hpp"
#include "twip/analysis/roa_certificate.hpp"
#include "twip/models/models.hpp"

namespace twip::testing {

/// twip's default `type` at 12 V on exact with the paper robot; period 0 = continuous.
inline RunSpecification paper_lqr_on_exact(const std::string& type = "lqr", double period_s = 0.0) {
  RunSpecification run;
  run.model = "exact";
  run.robot = paper_robot_params();
  run.controller.type = run.controller.label = type;
  run.controller.options.saturation_V = 12.0;
  run.controller.options.sample_period_s = period_s;
  return run;
}

inline CertificateLoop paper_lqr_loop(double period_s = 0.0) {
  const RecoverySimulator sim(paper_lqr_on_exact("lqr", period_s), RecoveryCriterion{});
  return certificate_loop(sim.spec(), sim.designed());
}

}  // namespace twip::testing
