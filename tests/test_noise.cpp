// The measurement noise generator alone (twip/sim/noise.hpp): moments, reproducibility,
// independence, and its deterministic log and cosine.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sample_statistics.hpp"
#include "twip/sim/noise.hpp"

namespace twip {
namespace {

using testing::correlation;
using testing::Moments;
using testing::moments;

std::vector<double> draws(std::uint64_t seed, int channel, std::uint64_t n,
                          std::uint64_t first = 0) {
  std::vector<double> x;
  x.reserve(n);
  for (std::uint64_t j = first; j < first + n; ++j) x.push_back(standard_normal(seed, j, channel));
  return x;
}

TEST(MeasurementNoise, StandardNormalHasTheMomentsOfAGaussian) {
  // 1e5 draws: standard errors of the sample mean 1/sqrt(n) = 0.0032, of the variance
  // sqrt(2/n) = 0.0045, of the kurtosis sqrt(24/n) = 0.015 (Gaussian fourth-moment formula),
  // of the two-sigma tail fraction sqrt(p(1-p)/n) = 6.6e-4 with p = 0.0455. Five standard
  // errors: a correct generator fails one check with probability ~6e-7 (and the draws are
  // fixed, so the test is deterministic), while a wrong scale (variance 2 or 1/2), a uniform
  // in disguise (kurtosis 1.8) or a missing Box–Muller factor miss by hundreds of them.
  const double n = 1e5;
  for (const std::uint64_t seed : {0ULL, 1ULL, 0xdeadbeefULL}) {
    for (int channel : {0, 2, 5}) {
      const Moments m = moments(draws(seed, channel, static_cast<std::uint64_t>(n)));
      std::printf("seed %llu channel %d: mean %+.4f variance %.4f kurtosis %.3f P(|x|>2) %.4f\n",
                  static_cast<unsigned long long>(seed), channel, m.mean, m.variance, m.kurtosis,
                  m.tail_2sigma);
      EXPECT_LT(std::abs(m.mean), 5 / std::sqrt(n));
      EXPECT_LT(std::abs(m.variance - 1.0), 5 * std::sqrt(2 / n));
      EXPECT_LT(std::abs(m.kurtosis - 3.0), 5 * std::sqrt(24 / n));
      const double p = std::erfc(2.0 / std::sqrt(2.0));  // P(|x| > 2) = 0.0455
      EXPECT_LT(std::abs(m.tail_2sigma - p), 5 * std::sqrt(p * (1 - p) / n));
    }
  }
}

TEST(MeasurementNoise, DrawsAreReproducibleAndIndependentAcrossSeedsChannelsAndCounters) {
  // Sample correlations of independent streams over n = 1e5 draws have standard error
  // 1/sqrt(n) = 0.0032; five of them bound every pair below.
  const std::uint64_t n = 100000;
  const double bound = 5 / std::sqrt(static_cast<double>(n));
  const std::vector<double> a = draws(42, 0, n);
  EXPECT_EQ(a, draws(42, 0, n));  // a pure function of (seed, counter, channel)
  // A later slice is the same numbers: the counter, not a hidden state, selects a draw.
  const std::vector<double> tail = draws(42, 0, 10, n - 10);
  EXPECT_TRUE(std::equal(tail.begin(), tail.end(), a.end() - 10));

  const std::vector<double> other_seed = draws(43, 0, n);
  long equal = 0;
  for (std::uint64_t j = 0; j < n; ++j) equal += a[j] == other_seed[j];
  EXPECT_EQ(equal, 0);
  std::vector<std::pair<const char*, double>> r = {
      {"seed 42 vs 43", correlation(a, other_seed)},
      {"channel 0 vs 1", correlation(a, draws(42, 1, n))},
      {"channel 2 vs 3", correlation(draws(42, 2, n), draws(42, 3, n))},
      {"channel 0 vs 5", correlation(a, draws(42, 5, n))},
      {"counter j vs j+1", correlation(std::vector<double>(a.begin(), a.end() - 1),
                                       std::vector<double>(a.begin() + 1, a.end()))},
      // squares: dependence that leaves the linear correlation at zero still shows here
      {"channel 0 vs 1, squared", [&] {
         std::vector<double> a2, b2;
         const std::vector<double> b = draws(42, 1, n);
         for (std::uint64_t j = 0; j < n; ++j) a2.push_back(a[j] * a[j]), b2.push_back(b[j] * b[j]);
         return correlation(a2, b2);
       }()}};
  for (const auto& [what, value] : r) {
    std::printf("correlation %-26s %+.5f (bound %.4f)\n", what, value, bound);
    EXPECT_LT(std::abs(value), bound) << what;
  }
}

TEST(MeasurementNoise, TheDeterministicLogAndCosineMatchTheLibraryToAFewUlp) {
  // noise_detail::log and cos_turns replace std::log / std::cos (not correctly rounded, so
  // not the same on every platform) by +, *, /, fma only. Reference: long double (64-bit
  // mantissa on x86-64, 113 on AArch64), so the reference itself is exact to ~1e-19.
  // Bounds: 4 ulp relative for log (each of the ~25 rounded operations costs at most 0.5 ulp
  // but they mostly cancel; measured below), 4e-16 absolute for cos (values <= 1).
  const long double pi = 3.141592653589793238462643383279502884L;
  double worst_log_ulp = 0.0, worst_cos = 0.0;
  auto check = [&](double u) {
    if (u > 0.0) {
      const long double ref = std::log(static_cast<long double>(u));
      if (ref != 0.0L) {
        const double ulp = std::abs(std::nextafter(static_cast<double>(ref), 0.0) -
                                    static_cast<double>(ref));
        worst_log_ulp = std::max(
            worst_log_ulp, static_cast<double>(std::abs(noise_detail::log(u) - ref)) / ulp);
      } else {
        EXPECT_EQ(noise_detail::log(u), 0.0);
      }
    }
    if (u < 1.0) {
      const long double ref = std::cos(2 * pi * static_cast<long double>(u));
      worst_cos = std::max(worst_cos,
                           static_cast<double>(std::abs(noise_detail::cos_turns(u) - ref)));
    }
  };
  for (std::uint64_t j = 0; j < 200000; ++j)
    check(static_cast<double>(noise_detail::splitmix64(j) >> 11) * 0x1p-53);
  // the ends of (0, 1] and the reduction boundaries
  for (double u : {0x1p-53, 0x1p-30, 1e-3, 0.125, 0.25, 0.5, 0.75, 0.7071067811865476,
                   1.0 - 0x1p-53, 1.0})
    for (double v : {std::nextafter(u, 0.0), u, std::nextafter(u, 2.0)}) check(v);
  std::printf("log: worst error %.2f ulp; cos(2 pi u): worst absolute error %.3g\n",
              worst_log_ulp, worst_cos);
  EXPECT_LE(worst_log_ulp, 4.0);
  EXPECT_LE(worst_cos, 4e-16);
  EXPECT_EQ(noise_detail::cos_turns(0.0), 1.0);
  EXPECT_EQ(noise_detail::cos_turns(0.5), -1.0);
  EXPECT_EQ(noise_detail::log(1.0), 0.0);
}

}  // namespace
}  // namespace twip
