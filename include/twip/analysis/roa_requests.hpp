#pragma once
/// @file What a region-of-attraction analysis asks (docs/robustness.md): the recovery
/// criterion, the ray search, a slice, a volume box. Plain values with no dependency on the
/// run pipeline, so an experiment file's `roa:` section holds them (twip/experiment/
/// experiment.hpp) and twip/analysis/region_of_attraction.hpp computes them.
#include <cstdint>
#include <string>
#include <vector>

#include "twip/types.hpp"

namespace twip {

/// When a run from x0 counts as recovered: it ran its whole duration with status ok (never
/// past the fall limit, not diverged, not lifted or slipped) and its final state is back at
/// upright rest within these tolerances. Position s and heading are not judged (the loop
/// brings them back too, but slowly and a displaced rest is still upright rest).
struct RecoveryCriterion {
  double pitch_rad = 1e-3;           ///< |pitch(T)| <=
  double pitch_rate_radps = 1e-2;    ///< |pitch_rate(T)| <=
  double v_mps = 1e-2;               ///< |v(T)| <=
  double heading_rate_radps = 1e-2;  ///< |heading_rate(T)| <=
  double duration_s = 10.0;          ///< T, the run's length, s
  double fall_pitch_rad = 1.2;       ///< the run fails once |pitch| passes this, rad
};

/// One field of the criterion: its name (a study's `roa.criterion` key, the JSON's, and for
/// the tolerances `twip roa --settle`'s), its unit and meaning. The one list of them.
struct CriterionField {
  const char* name;
  double RecoveryCriterion::*member;
  const char* unit;
  const char* doc;
  bool settle;  ///< a final-state tolerance (--settle), not the run's length or fall limit
};
const std::vector<CriterionField>& recovery_criterion_fields();

/// Throws InputError(source, key_prefix + field, ...) for a non-positive or non-finite field.
void validate_recovery_criterion(const RecoveryCriterion& c, const std::string& source,
                                 const std::string& key_prefix);

/// A ray search: x0 = a d for a >= 0. The bracket starts at [0, initial_scale] and doubles
/// until a run fails or a passes max_scale; then bisection to relative_tolerance.
struct RaySearch {
  double initial_scale = 0.05;
  double max_scale = 100.0;
  double relative_tolerance = 1e-3;
  int max_midpoints = 60;
};

/// A 2-D recovery map: initial states x = x_base with x[axis_x], x[axis_y] on a grid, plus
/// the boundary traced along `boundary_rays` rays of the plane at equal angles (in the
/// coordinates scaled by the grid's half-widths, so the angles cover the picture evenly).
struct SliceRequest {
  int axis_x = kPitch, axis_y = kPitchRate;
  double x_min = -0.3, x_max = 0.3, y_min = -3.0, y_max = 3.0;
  int nx = 21, ny = 21;
  int boundary_rays = 16;  ///< 0 = none
  State base = State::Zero();
};

/// The slice of states axis_x, axis_y (StateIndex) on the default picture around rest: half-
/// widths s 0.5 m, v 2 m/s, pitch 0.3 rad, pitch_rate 3 rad/s, heading 0.5 rad,
/// heading_rate 5 rad/s; 21 x 21 points, 16 boundary rays.
SliceRequest default_slice(int axis_x, int axis_y);

/// The rays when none are given: pitch, (pitch, pitch_rate) = (1, -3), v, (pitch, v) = (1, -2).
const std::vector<State>& default_roa_rays();

/// A Monte-Carlo estimate of the region's volume inside the box [low, high] (components with
/// low = high are fixed, not sampled; the volume is that of the sampled components).
struct VolumeRequest {
  State low = State::Zero(), high = State::Zero();
  long samples = 200;
  std::uint64_t seed = 1;
  double confidence = 0.95;  ///< of the Wilson score interval
};

}  // namespace twip
