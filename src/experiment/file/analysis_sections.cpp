// The keys of an experiment file's `roa:` and `robustness:` sections (experiment_schema.hpp),
// and their readers: what `twip roa` and `twip robustness` take as flags, as YAML.
#include <algorithm>
#include <cmath>
#include <set>

#include "experiment_schema.hpp"
#include "twip/analysis/roa_analysis.hpp"
#include "twip/analysis/robust_stability.hpp"

namespace twip::experiment_schema {
namespace {

using nlohmann::json;
using schema::Field;

constexpr long kMaxRays = 64;     // each ray is a bisection of some 20 runs
constexpr long kMaxSlices = 8;    // each slice up to 400 x 400 runs

long state_index(const Field& f) {
  const std::string name = f.string();
  const auto& names = state_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end())
    f.fail("unknown state; expected " + one_of(std::vector<std::string>(names.begin(), names.end())));
  return it - names.begin();
}

/// {pitch: 1, pitch_rate: -3}: a state by its nonzero components (the others 0).
State read_state(const Field& f) {
  f.require_map();
  f.only_keys(std::set<std::string>(state_names().begin(), state_names().end()));
  State x = State::Zero();
  for (int i = 0; i < 6; ++i) {
    if (!f.has(state_names()[i])) continue;
    const Field c = f.child(state_names()[i]);
    x[i] = c.number();
    if (!std::isfinite(x[i])) c.fail("must be a finite number");
  }
  return x;
}

/// A mapping's keys in their section, then the section read.
template <class S>
S read_section(const Field& f, const schema::Section<S>& keys, S s = S{}) {
  f.require_map();
  f.only_keys(schema::names(keys));
  schema::read(f, keys, s);
  return s;
}

/// A non-empty list of distinct names out of `allowed` (`allowed_what` names it in messages).
std::vector<std::string> model_list(const Field& f, const std::vector<std::string>& allowed,
                                    const std::string& allowed_what) {
  f.require_sequence();
  if (f.node.size() == 0) f.fail("needs at least one model");
  std::vector<std::string> out;
  for (size_t i = 0; i < f.node.size(); ++i) {
    const std::string name = f.item(i).string();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      f.item(i).fail("not one of " + allowed_what);
    if (std::find(out.begin(), out.end(), name) != out.end()) f.item(i).fail("given twice");
    out.push_back(name);
  }
  return out;
}

}  // namespace

const schema::Section<RecoveryCriterion>& recovery_criterion_keys() {
  static const schema::Section<RecoveryCriterion> keys = [] {
    schema::Section<RecoveryCriterion> out;
    for (const CriterionField& c : recovery_criterion_fields())
      out.push_back(schema::number<RecoveryCriterion>(
          c.name, c.member, c.unit, std::string(c.doc) + ", > 0", [](const Field& f, double v) {
            if (!(std::isfinite(v) && v > 0.0)) f.fail("must be a finite number > 0");
          }));
    return out;
  }();
  return keys;
}

const schema::Section<SliceRequest>& roa_slice_keys() {
  using S = SliceRequest;
  static const schema::Section<S> keys{
      {"axes", "", "two different states, e.g. [pitch, pitch_rate]", true,
       [](const Field& f, S& s) {
         f.require_sequence();
         if (f.node.size() != 2) f.fail("needs two state names");
         const int x = static_cast<int>(state_index(f.item(0)));
         const int y = static_cast<int>(state_index(f.item(1)));
         if (x == y) f.fail("two different states");
         s = default_slice(x, y);  // the box, grid and rays default to the axes' picture
       },
       [](const S& s) { return json{state_names()[s.axis_x], state_names()[s.axis_y]}; }},
      {"box", "axes'", "[x_min, x_max, y_min, y_max]; default ±(s 0.5, v 2, pitch 0.3, "
       "pitch_rate 3, heading 0.5, heading_rate 5) on each axis", false,
       [](const Field& f, S& s) {
         const std::vector<double> b = f.numbers();
         if (b.size() != 4 || !std::all_of(b.begin(), b.end(), [](double v) { return std::isfinite(v); }))
           f.fail("needs 4 finite numbers: x_min, x_max, y_min, y_max");
         if (!(b[1] > b[0] && b[3] > b[2])) f.fail("expected x_min, x_max, y_min, y_max with max > min");
         s.x_min = b[0], s.x_max = b[1], s.y_min = b[2], s.y_max = b[3];
       },
       [](const S& s) { return json{s.x_min, s.x_max, s.y_min, s.y_max}; }},
      {"grid", "", "grid points per axis, 2 to 400", false,
       [](const Field& f, S& s) { s.nx = s.ny = static_cast<int>(f.integer(2, 400)); },
       [](const S& s) { return json(s.nx); }},
      {"rays", "", "rays tracing the boundary at equal angles, 0 to 360", false,
       [](const Field& f, S& s) { s.boundary_rays = static_cast<int>(f.integer(0, 360)); },
       [](const S& s) { return json(s.boundary_rays); }}};
  return keys;
}

const schema::Section<VolumeRequest>& roa_volume_keys() {
  using V = VolumeRequest;
  static const schema::Section<V> keys{
      {"box", "states'", "{state: half-width >= 0}: the box ±half-width about rest", true,
       [](const Field& f, V& v) {
         const State half = read_state(f);
         if ((half.array() < 0.0).any()) f.fail("half-widths must be >= 0");
         if (!(half.array() > 0.0).any()) f.fail("needs a half-width > 0");
         v.low = -half, v.high = half;
       },
       [](const V& v) { return state_json(v.high); }},
      {"samples", "", "Monte-Carlo samples, 1 to 10^7", false,
       [](const Field& f, V& v) { v.samples = f.integer(1, 10000000); },
       [](const V& v) { return json(v.samples); }},
      {"seed", "", "the samples' generator seed", false,
       [](const Field& f, V& v) { v.seed = static_cast<std::uint64_t>(f.integer(0, 1L << 53)); },
       [](const V& v) { return json(v.seed); }},
      schema::number<V>("confidence", &V::confidence, "", "of the Wilson score interval, in (0, 1)",
                        [](const Field& f, double c) {
                          if (!(c > 0.0 && c < 1.0)) f.fail("must be in (0, 1)");
                        })};
  return keys;
}

const schema::Section<RoaStudy>& roa_keys() {
  using R = RoaStudy;
  static const schema::Section<R> keys{
      schema::code_read_key<R>("models", &R::models, "of the experiment's models; default all"),
      schema::code_read_key<R>("map_models", &R::map_models,
                               "of `models`, those the slices and the volume run on; default the "
                               "first of `models`"),
      schema::code_read_key<R>("scenario", &R::scenario,
                               "the scenario whose settings (saturation, sensors, slope) the runs "
                               "take; default the first"),
      {"criterion", "", "when a run counts as recovered (table below)", false,
       [](const Field& f, R& r) { r.criterion = read_section(f, recovery_criterion_keys()); },
       [](const R& r) { return schema::to_json(recovery_criterion_keys(), r.criterion); }},
      {"rays", "", "[{state: component}]: directions of the ray limits; default pitch, "
       "(pitch, pitch_rate) = (1, -3), v, (pitch, v) = (1, -2)", false, nullptr,
       [](const R& r) {
         json rays = json::array();
         for (const State& d : r.rays) rays.push_back(state_json(d));
         return rays;
       }},
      schema::number<R>("tolerance", &R::tolerance, "",
                        "relative width of each ray's final bracket, in (0, 1)",
                        [](const Field& f, double v) {
                          if (!(v > 0.0 && v < 1.0)) f.fail("must be in (0, 1)");
                        }),
      {"certify", "", "true: the certified inner estimate for each loop it covers (exact, "
       "static state feedback, continuous or sampled); the others say why not", false,
       [](const Field& f, R& r) { r.certify = f.boolean(); },
       [](const R& r) { return json(r.certify); }},
      {"slices", "", "[{axes, box, grid, rays}]: recovery maps (table below)", false, nullptr,
       [](const R& r) {
         json slices = json::array();
         for (const SliceRequest& s : r.slices) slices.push_back(schema::to_json(roa_slice_keys(), s));
         return slices;
       }},
      {"volume", "", "{box, samples, seed, confidence}: the Monte-Carlo volume (table below)",
       false, nullptr,
       [](const R& r) { return r.volume ? schema::to_json(roa_volume_keys(), *r.volume) : json(); }}};
  return keys;
}

const schema::Section<RobustnessStudy>& robustness_keys() {
  using R = RobustnessStudy;
  static const schema::Section<R> keys{
      schema::code_read_key<R>("vary", &R::vary,
                               "the parameter box, as `twip robustness --vary`: "
                               "KEY=±X%,KEY=+-X,KEY=LO..HI (robot keys)", true),
      schema::whole_number<R>("max_boxes", &R::max_boxes, 1, 100000000,
                              "branch-and-bound budget per attempted lower bound")};
  return keys;
}

RoaStudy read_roa(const schema::Field& f, const Experiment& e) {
  RoaStudy r;
  r.models = e.models;
  r.scenario = e.scenarios.front().name;
  r = read_section(f, roa_keys(), r);
  if (f.has("models")) r.models = model_list(f.child("models"), e.models, "the experiment's models");
  r.map_models = {r.models.front()};
  if (f.has("map_models")) r.map_models = model_list(f.child("map_models"), r.models, "roa.models");
  if (f.has("scenario")) {
    r.scenario = f.child("scenario").string();
    if (std::none_of(e.scenarios.begin(), e.scenarios.end(),
                     [&](const NamedScenario& s) { return s.name == r.scenario; }))
      f.child("scenario").fail("no scenario of that name");
  }
  if (f.has("rays")) {
    const Field rays = f.child("rays");
    rays.require_sequence();
    if (rays.node.size() == 0 || static_cast<long>(rays.node.size()) > kMaxRays)
      rays.fail("needs 1 to " + std::to_string(kMaxRays) + " rays");
    r.rays.clear();
    for (size_t i = 0; i < rays.node.size(); ++i) {
      r.rays.push_back(read_state(rays.item(i)));
      if (r.rays.back().norm() == 0.0) rays.item(i).fail("a ray needs a nonzero direction");
    }
  }
  if (f.has("slices")) {
    const Field slices = f.child("slices");
    slices.require_sequence();
    if (static_cast<long>(slices.node.size()) > kMaxSlices)
      slices.fail("at most " + std::to_string(kMaxSlices) + " slices");
    for (size_t i = 0; i < slices.node.size(); ++i)
      r.slices.push_back(read_section(slices.item(i), roa_slice_keys()));
  }
  if (f.has("volume")) r.volume = read_section(f.child("volume"), roa_volume_keys());
  return r;
}

RobustnessStudy read_robustness(const schema::Field& f, const Experiment& e) {
  RobustnessStudy r = read_section(f, robustness_keys());
  r.vary = f.child("vary").string();
  parse_parameter_ranges(r.vary, e.robot, f.file, f.child("vary").path);  // refused here, not later
  return r;
}

}  // namespace twip::experiment_schema
