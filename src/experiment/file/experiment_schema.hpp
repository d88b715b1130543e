#pragma once
// The keys of each part of an experiment file, declared once (schema.hpp): the reader
// (experiment_file.cpp), the experiment.json writer (experiment_json.cpp) and the key
// reference (experiment_reference.cpp, docs/experiment_files.md) all use these.
#include <string>
#include <vector>

#include "schema.hpp"
#include "twip/experiment/experiment.hpp"

namespace twip::experiment_schema {

/// A key that is read by code (it needs other parts of the file) but written and documented here.
struct TopLevelKey {
  std::string name;
  std::string doc;
};

/// The top-level keys of an experiment file, in reading order.
const std::vector<TopLevelKey>& top_level_keys();

/// One scenario (`scenario:` or an item of `scenarios:`): name, x0, ..., measurement.
const schema::Section<NamedScenario>& scenario_keys();
const schema::Section<Measurement>& measurement_keys();
/// The keys of a scenario's `excitation` (twip/sim/excitation.hpp).
const schema::Section<Excitation>& excitation_keys();
const schema::Section<ReferencePoint>& reference_point_keys();
const schema::Section<Payload>& payload_keys();
const schema::Section<ModelOptions>& model_options_keys();
/// The mujoco model's keys (mujoco_*), part of model_options_keys().
const schema::Section<MujocoOptions>& mujoco_options_keys();
/// Every controller's keys besides its kind's (name and type are read first, by code).
const schema::Section<ControllerSpec>& controller_keys();
const schema::Section<Bisection>& bisection_keys();
/// Each item of `sweeps:` (experiment.json holds param and the resolved values).
const schema::Section<SweepAxis>& sweep_axis_keys();
/// The `sampling:` part as the file has it (Experiment keeps random_sampling, random_count).
struct SamplingKeys {};
/// `sampling:` (read and written by code: count belongs to mode random only).
const schema::Section<SamplingKeys>& sampling_keys();
/// Each item of `animations:` (read by code: the names must exist in the experiment).
const schema::Section<Animation>& animation_keys();

/// `roa:` and `robustness:` (analysis_sections.cpp): their keys, the criterion's (from
/// recovery_criterion_fields()), a slice's and the volume's. `models`, `scenario`, `rays`,
/// `slices` and `volume` are read by read_roa (they need the rest of the experiment).
const schema::Section<RoaStudy>& roa_keys();
const schema::Section<RecoveryCriterion>& recovery_criterion_keys();
const schema::Section<SliceRequest>& roa_slice_keys();
const schema::Section<VolumeRequest>& roa_volume_keys();
const schema::Section<RobustnessStudy>& robustness_keys();
/// The sections read against the experiment read so far (its models, scenarios, robot).
RoaStudy read_roa(const schema::Field& f, const Experiment& e);
RobustnessStudy read_robustness(const schema::Field& f, const Experiment& e);

/// A disturbance entry of its kind (type and t first, then the kind's keys).
Disturbance read_disturbance(const schema::Field& f);
nlohmann::json disturbance_json(const Disturbance& d);
nlohmann::json reference_json(const Reference& r);
/// A list of reference points (reference_point_keys), at least one.
Reference read_reference(const schema::Field& f);

}  // namespace twip::experiment_schema
