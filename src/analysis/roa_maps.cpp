// Recovery maps (2-D slices) and the Monte-Carlo volume of a region of attraction
// (twip/analysis/region_of_attraction.hpp).
#include <cmath>
#include <stdexcept>

#include "twip/analysis/region_of_attraction.hpp"
#include "twip/errors.hpp"
#include "twip/format.hpp"
#include "twip/sim/noise.hpp"

namespace twip {
namespace {

std::vector<double> grid(double lo, double hi, int n) {
  std::vector<double> g(n);
  for (int i = 0; i < n; ++i) g[i] = n == 1 ? lo : lo + (hi - lo) * i / (n - 1);
  return g;
}

void check_slice(const SliceRequest& r) {
  if (r.axis_x < 0 || r.axis_x > 5 || r.axis_y < 0 || r.axis_y > 5 || r.axis_x == r.axis_y)
    throw std::invalid_argument("recovery_slice: two different state axes");
  if (r.nx < 1 || r.ny < 1 || r.boundary_rays < 0 || !(r.x_max > r.x_min) || !(r.y_max > r.y_min))
    throw std::invalid_argument("recovery_slice: an empty grid");
}

/// A uniform number in [0, 1) from the counter-based generator: the top 53 bits of a
/// splitmix64 hash of (seed, sample, component).
double uniform(std::uint64_t seed, std::uint64_t sample, int component) {
  using noise_detail::splitmix64;
  const std::uint64_t h =
      splitmix64(splitmix64(splitmix64(seed) ^ sample) ^ static_cast<std::uint64_t>(component + 1));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

/// The standard normal quantile at p in (0, 1), by bisection on erfc (to ~1e-15).
double normal_quantile(double p) {
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

Slice recovery_slice(const RecoverySimulator& sim, const SliceRequest& request,
                     const RaySearch& search, int jobs) {
  check_slice(request);
  Slice s;
  s.request = request;
  s.xs = grid(request.x_min, request.x_max, request.nx);
  s.ys = grid(request.y_min, request.y_max, request.ny);
  s.recovered.assign(static_cast<size_t>(request.nx) * request.ny, 0);
  parallel_indices(static_cast<long>(s.recovered.size()), jobs, [&](long k) {
    State x0 = request.base;
    x0[request.axis_x] = s.xs[k % request.nx];
    x0[request.axis_y] = s.ys[k / request.nx];
    s.recovered[k] = sim.attempt(x0).recovered ? 1 : 0;
  });
  // Boundary rays at equal angles of the picture: direction (hx cos, hy sin) with the grid's
  // half-widths, from the base state's plane coordinates (rays start at the origin).
  const double hx = 0.5 * (request.x_max - request.x_min),
               hy = 0.5 * (request.y_max - request.y_min);
  std::vector<State> directions;
  for (int k = 0; k < request.boundary_rays; ++k) {
    const double angle = 2.0 * M_PI * k / request.boundary_rays;
    State d = State::Zero();
    d[request.axis_x] = hx * std::cos(angle);
    d[request.axis_y] = hy * std::sin(angle);
    directions.push_back(d);
  }
  s.boundary = ray_limits(sim, directions, search, jobs);
  return s;
}

std::array<double, 2> wilson_interval(long k, long n, double confidence) {
  if (n <= 0 || k < 0 || k > n || !(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("wilson_interval: need 0 <= k <= n, n > 0, 0 < confidence < 1");
  const double z = normal_quantile(0.5 + 0.5 * confidence), p = static_cast<double>(k) / n;
  const double denom = 1.0 + z * z / n, centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

VolumeEstimate roa_volume(const RecoverySimulator& sim, const VolumeRequest& r, int jobs) {
  if (r.samples < 1 || !(r.confidence > 0.0 && r.confidence < 1.0))
    throw std::invalid_argument("roa_volume: samples >= 1 and 0 < confidence < 1");
  VolumeEstimate e;
  e.box_volume = 1.0;
  for (int i = 0; i < 6; ++i) {
    if (!(r.high[i] >= r.low[i])) throw std::invalid_argument("roa_volume: high < low");
    if (r.high[i] > r.low[i]) e.box_volume *= r.high[i] - r.low[i];
  }
  std::vector<std::uint8_t> hit(r.samples, 0);
  parallel_indices(r.samples, jobs, [&](long k) {
    State x0 = r.low;
    for (int i = 0; i < 6; ++i) x0[i] += (r.high[i] - r.low[i]) * uniform(r.seed, k, i);
    hit[k] = sim.attempt(x0).recovered ? 1 : 0;
  });
  e.samples = r.samples;
  for (const std::uint8_t h : hit) e.recovered += h;
  e.fraction = static_cast<double>(e.recovered) / e.samples;
  const auto ci = wilson_interval(e.recovered, e.samples, r.confidence);
  e.fraction_low = ci[0];
  e.fraction_high = ci[1];
  e.volume = e.fraction * e.box_volume;
  e.volume_low = ci[0] * e.box_volume;
  e.volume_high = ci[1] * e.box_volume;
  return e;
}

}  // namespace twip
