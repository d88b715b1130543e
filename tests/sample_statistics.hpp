#pragma once
// Sample statistics shared by the noise-generator and measurement-loop tests.
#include <algorithm>
#include <cmath>
#include <vector>

namespace twip::testing {

/// Sample mean, unbiased variance, kurtosis and two-sigma tail fraction of x.
struct Moments {
  double mean = 0, variance = 0, kurtosis = 0, tail_2sigma = 0;  // tail: fraction |x| > 2
};
inline Moments moments(const std::vector<double>& x) {
  Moments m;
  const double n = static_cast<double>(x.size());
  for (double v : x) m.mean += v / n;
  double m4 = 0.0;
  for (double v : x) {
    const double d = v - m.mean;
    m.variance += d * d / (n - 1);
    m4 += d * d * d * d / n;
    if (std::abs(v) > 2.0) m.tail_2sigma += 1.0 / n;
  }
  m.kurtosis = m4 / (m.variance * m.variance);
  return m;
}

/// Pearson sample correlation of the first min(|a|, |b|) entries.
inline double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = std::min(a.size(), b.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

}  // namespace twip::testing
