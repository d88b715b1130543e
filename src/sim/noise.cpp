#include "twip/sim/noise.hpp"

#include <cfloat>
#include <cmath>
#include <initializer_list>
#include <limits>

// The bit-for-bit guarantee of noise.hpp rests on these two properties.
static_assert(std::numeric_limits<double>::is_iec559, "noise.cpp needs IEEE-754 binary64 doubles");
static_assert(FLT_EVAL_METHOD == 0,
              "noise.cpp needs double arithmetic without excess precision (FLT_EVAL_METHOD 0)");

namespace twip {
namespace {
constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;  // 2^64 / golden ratio, splitmix64's gamma
}  // namespace

namespace noise_detail {

std::uint64_t splitmix64(std::uint64_t x) {
  x += kGolden;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Every multiply-add below is an explicit std::fma: a compiler may not contract a*b + c into an
// fma on one platform and leave it on another, so the rounding is the same everywhere.

double log(double x) {
  // ln 2 split so that e * kLn2Hi is exact for every binary64 exponent (fdlibm's constants).
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
  constexpr double kSqrtHalf = 0.70710678118654752440;
  int e = 0;
  double m = std::frexp(x, &e);  // exact: m in [1/2, 1)
  if (m < kSqrtHalf) {
    m *= 2.0;
    --e;
  }  // m in [sqrt(1/2), sqrt(2))
  // ln m = 2 atanh(t) = 2 (t + t^3/3 + t^5/5 + ...), |t| <= 0.1716: the term t^23/23 is below
  // 2^-53 relative, so 1/3 .. 1/21 suffice.
  const double t = (m - 1.0) / (m + 1.0);  // m - 1 is exact (Sterbenz)
  const double s = t * t;
  double p = 1.0 / 21;
  for (const double c : {1.0 / 19, 1.0 / 17, 1.0 / 15, 1.0 / 13, 1.0 / 11, 1.0 / 9, 1.0 / 7,
                         1.0 / 5, 1.0 / 3})
    p = std::fma(p, s, c);
  const double two_t = 2.0 * t;
  const double ln_m = std::fma(two_t, s * p, two_t);
  const double de = static_cast<double>(e);
  return std::fma(de, kLn2Hi, std::fma(de, kLn2Lo, ln_m));
}

double cos_turns(double u) {
  // Taylor coefficients in v of cos(pi/2 v) and sin(pi/2 v)/v, powers of v^2: (-1)^k
  // (pi/2)^2k / (2k)! and (-1)^k (pi/2)^(2k+1) / (2k+1)!, correctly rounded (50-digit mpmath).
  // On v in [0, 1/2] (angle <= pi/4) the first neglected terms are 2e-18 and 8e-20.
  static constexpr double kCos[] = {1.0,
                                    -1.2337005501361697,
                                    0.25366950790104803,
                                    -0.02086348076335296,
                                    0.0009192602748394266,
                                    -2.5202042373060607e-05,
                                    4.710874778818172e-07,
                                    -6.386603083791852e-09,
                                    6.565963114979473e-11};
  static constexpr double kSin[] = {1.5707963267948966,
                                    -0.6459640975062463,
                                    0.07969262624616705,
                                    -0.004681754135318688,
                                    0.00016044118478735983,
                                    -3.598843235212085e-06,
                                    5.692172921967927e-08,
                                    -6.688035109811468e-10,
                                    6.0669357311061955e-12};
  constexpr int n_terms = sizeof(kCos) / sizeof(kCos[0]);
  // Exact reduction: 2 pi u = (pi/2)(quarter + r), quarter in {0, 1, 2, 3}, r in [0, 1).
  const double q = 4.0 * u;
  const int quarter = static_cast<int>(q);
  const double r = q - quarter;  // exact
  const bool mirrored = r > 0.5;
  const double v = mirrored ? 1.0 - r : r;  // exact (Sterbenz); cos(pi/2 r) = sin(pi/2 v)
  const double v2 = v * v;
  double c = kCos[n_terms - 1], s = kSin[n_terms - 1];
  for (int k = n_terms - 2; k >= 0; --k) {
    c = std::fma(c, v2, kCos[k]);
    s = std::fma(s, v2, kSin[k]);
  }
  s *= v;
  const double cos_r = mirrored ? s : c;  // cos(pi/2 r)
  const double sin_r = mirrored ? c : s;  // sin(pi/2 r)
  switch (quarter & 3) {
    case 0: return cos_r;
    case 1: return -sin_r;
    case 2: return -cos_r;
    default: return sin_r;
  }
}

}  // namespace noise_detail

double standard_normal(std::uint64_t seed, std::uint64_t counter, int channel) {
  using noise_detail::splitmix64;
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ counter);
  h = splitmix64(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(channel)));
  const std::uint64_t a = splitmix64(h);  // the next two outputs of a splitmix64 stream at h
  const std::uint64_t b = splitmix64(h + kGolden);
  constexpr double kTwoPow53 = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = static_cast<double>((a >> 11) + 1) * kTwoPow53;  // (0, 1], exact
  const double u2 = static_cast<double>(b >> 11) * kTwoPow53;        // [0, 1), exact
  return std::sqrt(-2.0 * noise_detail::log(u1)) * noise_detail::cos_turns(u2);
}

}  // namespace twip
