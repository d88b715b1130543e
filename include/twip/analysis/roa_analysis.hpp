#pragma once
/// @file One loop's region-of-attraction analysis and one controller's parametric robustness,
/// as JSON: what `twip roa` and `twip robustness` print and what a study's `roa:` and
/// `robustness:` sections keep per entry (roa.json, robustness.json). One function per
/// analysis, so every front end gives the same numbers (docs/robustness.md).
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "twip/analysis/region_of_attraction.hpp"
#include "twip/analysis/roa_certificate.hpp"
#include "twip/analysis/robust_stability.hpp"

namespace twip {

/// Whether the inner estimate is asked for, and what a loop it does not cover means.
enum class Certify {
  no,
  required,       ///< a loop it does not cover is an InputError (`twip roa --certify`)
  where_covered,  ///< such a loop gets "certificate_note", the reason (a study's `certify`)
};

/// What the region-of-attraction analysis of one loop computes.
struct RoaAnalysis {
  std::vector<State> rays = default_roa_rays();  ///< directions, canonical state order
  RaySearch search;
  Certify certify = Certify::no;
  CertifyRequest certify_request;    ///< its rays: the straight-motion ones of `rays`
  std::vector<SliceRequest> slices;  ///< recovery maps
  std::optional<VolumeRequest> volume;
};

/// {"s": .., ...} with the nonzero components of x (canonical order).
nlohmann::json state_json(const State& x);

/// The analysis of `sim`'s loop: model, controller, saturation_V, control_dt, criterion,
/// rays (limits), certificate (against the rays' outer limits) or certificate_note, slices,
/// volume. The certificate's coverage is checked before any simulation.
nlohmann::json analyse_roa(const RecoverySimulator& sim, const RoaAnalysis& analysis, int jobs);

/// `twip robustness`'s analysis of `spec` designed on request.nominal (design_controller on
/// `model` = "exact", as a run designs it): the bounds of the continuous loop (or
/// "continuous_note" when the controller runs only sampled) and of the sampled loop at its
/// control_dt, as JSON. `rate_maps`: add each loop's rate map over the box scaled to 1.5 times
/// its upper bound (the figure's data). InputError (site.source, controller_key) for a
/// controller without a loop.
nlohmann::json analyse_robustness(RobustRequest request, const ControllerSpec& spec,
                                  const ModelOptions& options, const DesignSite& site,
                                  const std::string& controller_key, bool rate_maps);

}  // namespace twip
