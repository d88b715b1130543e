#pragma once
/// @file Counter-based, platform-independent Gaussian noise for measurement studies.
///
/// input:  (seed, counter, channel): which stream, which draw, which component
/// output: one standard normal number, a pure function of the three (no hidden state)
///
/// Why not <random>: std::normal_distribution's algorithm is implementation-defined (libstdc++,
/// libc++ and MSVC give different numbers for the same engine), and std::log / std::cos are not
/// correctly rounded either, so even a hand-written Box–Muller over them may differ in the last
/// bit between C libraries. Here every operation is IEEE-754 binary64 +, -, *, /, sqrt or an
/// explicit std::fma, all correctly rounded by the standard, so the result is bit-identical on
/// every platform with binary64 doubles evaluated without excess precision (FLT_EVAL_METHOD 0:
/// x86-64 SSE2, AArch64, ...; the source refuses to compile otherwise).
#include <cstdint>

namespace twip {

/// A standard normal draw N(0, 1) that depends only on (seed, counter, channel).
///  1. Hash: h = splitmix64 finalizer applied in turn to seed, counter and channel (each folded
///     in with xor before the next mix), then two further splitmix64 outputs a, b from h.
///  2. Uniforms from the top 53 bits: u1 = (a>>11 + 1) 2^-53 in (0, 1], u2 = (b>>11) 2^-53 in
///     [0, 1).
///  3. Box–Muller (cosine branch): sqrt(-2 ln u1) cos(2 pi u2), with the deterministic log and
///     cosine below. |result| <= sqrt(106 ln 2) = 8.57.
/// Draws for different (seed, counter, channel) behave as independent; channel is any int
/// (its 32-bit two's-complement pattern enters the hash).
double standard_normal(std::uint64_t seed, std::uint64_t counter, int channel);

namespace noise_detail {
/// splitmix64 finalizer (Steele, Lea, Flood 2014): a bijection of 64-bit words with full avalanche.
std::uint64_t splitmix64(std::uint64_t x);
/// ln(x) for finite x > 0 from arithmetic and fma only: x = m 2^e with m in [sqrt(1/2), sqrt(2)),
/// ln m = 2 atanh((m - 1)/(m + 1)) by its series; within ~2 ulp of the exact value.
double log(double x);
/// cos(2 pi u) for u in [0, 1), reduced exactly to a quarter turn and by Taylor polynomials on
/// [0, pi/4]; absolute error ~2e-16.
double cos_turns(double u);
}  // namespace noise_detail

}  // namespace twip
