#pragma once
// exact's upright linearization, its closed loop's characteristic polynomial and the Routh
// test, written once over the scalar type: double for points, interval::Interval for the
// enclosures of the certified lower bound (robust_stability.cpp).
#include <array>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "interval.hpp"
#include "twip/models/actuator.hpp"
#include "twip/models/robot_params.hpp"
#include "twip/types.hpp"

namespace twip::robust {

using interval::sqr;
inline double sqr(double x) { return x * x; }

/// The robot parameters that enter the upright linearization: the plant's, the motor's and
/// the actuator's (gear ratio N, efficiency eta, Coulomb and viscous friction at the motor,
/// mc, mv, and at the bearing, bc, bv, with the smoothing speed ws of the Coulomb terms).
template <class T>
struct UprightParams {
  T Mp, Ip, Iyaw, l, Mw, Iw, r, D, km, ke, R, g, N, eta, mc, mv, bc, bv, ws;
  /// The actuator at its defaults and not varied: the plain motor's b = k_m/R and
  /// k = k_m k_e/R are computed alone, so an interval enclosure is not widened by the
  /// rounding of the factors 1 and terms 0 (the sampled LQG proof was sensitive to it).
  bool plain_motor = false;
};

/// The slot of a robot_param_fields() key, or nullptr when the key does not enter. A slot of
/// the actuator's is about to vary: the parameters are then no longer the plain motor's.
template <class T>
T* upright_slot(UprightParams<T>& p, const std::string& key) {
  constexpr int kPlantSlots = 12;  // the entries before gear_ratio
  const std::pair<const char*, T UprightParams<T>::*> table[] = {
      {"chassis_mass", &UprightParams<T>::Mp},
      {"chassis_pitch_inertia", &UprightParams<T>::Ip},
      {"chassis_yaw_inertia", &UprightParams<T>::Iyaw},
      {"com_height", &UprightParams<T>::l},
      {"wheel_mass", &UprightParams<T>::Mw},
      {"wheel_inertia", &UprightParams<T>::Iw},
      {"wheel_radius", &UprightParams<T>::r},
      {"wheel_track", &UprightParams<T>::D},
      {"motor_torque_constant", &UprightParams<T>::km},
      {"motor_back_emf_constant", &UprightParams<T>::ke},
      {"motor_resistance", &UprightParams<T>::R},
      {"gravity", &UprightParams<T>::g},
      {"gear_ratio", &UprightParams<T>::N},
      {"gear_efficiency", &UprightParams<T>::eta},
      {"motor_coulomb_friction", &UprightParams<T>::mc},
      {"motor_viscous_friction", &UprightParams<T>::mv},
      {"bearing_coulomb_friction", &UprightParams<T>::bc},
      {"bearing_viscous_friction", &UprightParams<T>::bv},
      {"friction_smoothing_speed", &UprightParams<T>::ws}};
  for (int i = 0; i < static_cast<int>(std::size(table)); ++i)
    if (key == table[i].first) {
      if (i >= kPlantSlots) p.plain_motor = false;
      return &(p.*table[i].second);
    }
  return nullptr;
}

template <class T>
UprightParams<T> upright_params(const RobotParams& p) {
  return {p.chassis_mass,
          p.chassis_pitch_inertia,
          p.chassis_yaw_inertia,
          p.com_height,
          p.wheel_mass,
          p.wheel_inertia,
          p.wheel_radius,
          p.wheel_track,
          p.motor_torque_constant,
          p.motor_back_emf_constant,
          p.motor_resistance,
          p.gravity,
          p.gear_ratio,
          p.gear_efficiency,
          p.motor_coulomb_friction,
          p.motor_viscous_friction,
          p.bearing_coulomb_friction,
          p.bearing_viscous_friction,
          p.friction_smoothing_speed,
          is_plain_motor(p)};
}

/// Polynomial coefficients c[0] + c[1] s + ... + c[6] s^6.
template <class T>
using Poly = std::array<T, 7>;

template <class T>
Poly<T> poly_mul(const Poly<T>& a, const Poly<T>& b) {
  Poly<T> c;
  c.fill(T(0.0));
  for (int i = 0; i < 7; ++i)
    for (int j = 0; i + j < 7; ++j) c[i + j] += a[i] * b[j];
  return c;
}

/// The rows of the equations before the mass matrix is inverted: mass (v', pitch'',
/// heading'') = force(x) + input u, with exact's upright coefficients (exact_dynamics.cpp).
template <class T>
struct UprightEquations {
  std::array<std::array<T, 3>, 3>
      mass{};  ///< rows (F_s, F_pitch, heading torque) by (v', pitch'', heading'')
  std::array<std::array<T, 6>, 3> force{};  ///< by state
  std::array<std::array<T, 2>, 3> input{};  ///< by volt
};

template <class T>
UprightEquations<T> upright_equations(const UprightParams<T>& p) {
  const T two(2.0), zero(0.0);
  UprightEquations<T> e;
  for (auto& row : e.mass) row.fill(zero);
  for (auto& row : e.force) row.fill(zero);
  for (auto& row : e.input) row.fill(zero);
  // The wheel torque's slopes at rest (wheel_torque_slopes at w = 0): tau = b u - k w with
  // b = eta N k_m/R and k = eta N (k_m k_e/R) N + (eta N c_m + c_b)/w_s + eta N m_v N + b_v;
  // the plain motor's are k_m/R and k_m k_e/R.
  const T arm = p.D / (two * p.r), gear = p.eta * p.N;
  const T b = p.plain_motor ? p.km / p.R : gear * p.km / p.R;
  const T k = p.plain_motor ? p.km * p.ke / p.R
                            : gear * (p.km * p.ke / p.R) * p.N + (gear * p.mc + p.bc) / p.ws +
                                  gear * p.mv * p.N + p.bv;
  e.mass[0][0] = p.Mp + two * p.Mw + two * p.Iw / sqr(p.r);
  e.mass[0][1] = e.mass[1][0] = p.Mp * p.l;
  e.mass[1][1] = p.Ip + p.Mp * sqr(p.l);
  e.mass[2][2] = p.Iyaw + p.Mw * sqr(p.D) / two + p.Iw + p.Iw * sqr(p.D) / (two * sqr(p.r));
  e.force[0][kV] = -two * k / sqr(p.r);
  e.force[0][kPitchRate] = two * k / p.r;
  e.force[1][kV] = two * k / p.r;
  e.force[1][kPitch] = p.Mp * p.l * p.g;
  e.force[1][kPitchRate] = -two * k;
  e.force[2][kHeadingRate] = -(arm * k * p.D / p.r);
  e.input[0] = {b / p.r, b / p.r};
  e.input[1] = {-b, -b};
  e.input[2] = {arm * b, -(arm * b)};
  return e;
}

/// x' = A x + B u from the upright equations, the mass matrix inverted in closed form (its
/// (v', pitch'') block is 2 x 2, heading'' decoupled): exact_upright_linearization's A, B, and
/// for intervals the enclosure the sampled loop's certified bound discretizes.
template <class T>
struct UprightStateSpace {
  Eigen::Matrix<T, 6, 6> A;
  Eigen::Matrix<T, 6, 2> B;
};

template <class T>
UprightStateSpace<T> upright_state_space(const UprightEquations<T>& eq) {
  const auto& m = eq.mass;
  const T det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  const T zero(0.0), inverse[3][3] = {{m[1][1] / det, -(m[0][1] / det), zero},
                                      {-(m[1][0] / det), m[0][0] / det, zero},
                                      {zero, zero, T(1.0) / m[2][2]}};
  UprightStateSpace<T> out;
  out.A.setZero();
  out.B.setZero();
  out.A(kS, kV) = out.A(kPitch, kPitchRate) = out.A(kHeading, kHeadingRate) = T(1.0);
  const int rate_rows[3] = {kV, kPitchRate, kHeadingRate};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 6; ++j)
      out.A(rate_rows[i], j) = inverse[i][0] * eq.force[0][j] + inverse[i][1] * eq.force[1][j] +
                               inverse[i][2] * eq.force[2][j];
    for (int j = 0; j < 2; ++j)
      out.B(rate_rows[i], j) = inverse[i][0] * eq.input[0][j] + inverse[i][1] * eq.input[1][j] +
                               inverse[i][2] * eq.input[2][j];
  }
  return out;
}

/// det(mass) det(s I - (A - B K)) = det(mass s^2 - s N1 - N0), N0, N1 the closed-loop force
/// rows (force - input K) on q = (s, pitch, heading) and on their rates: the 3x3 determinant
/// of quadratics, expanded by permutations. det(mass) > 0 (a mass matrix), so the roots and
/// the Hurwitz property are those of the closed loop; no division by the mass matrix keeps
/// interval enclosures tight.
template <class T>
Poly<T> characteristic_polynomial(const UprightEquations<T>& eq,
                                  const Eigen::Matrix<double, 2, 6>& K) {
  const int q[3] = {kS, kPitch, kHeading}, qd[3] = {kV, kPitchRate, kHeadingRate};
  auto closed = [&](int row, int col) {
    return eq.force[row][col] - (eq.input[row][0] * T(K(0, col)) + eq.input[row][1] * T(K(1, col)));
  };
  std::array<std::array<Poly<T>, 3>, 3> e;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      e[i][j].fill(T(0.0));
      e[i][j][0] = -closed(i, q[j]);
      e[i][j][1] = -closed(i, qd[j]);
      e[i][j][2] = eq.mass[i][j];
    }
  const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  Poly<T> det;
  det.fill(T(0.0));
  for (int p = 0; p < 6; ++p) {
    const Poly<T> term =
        poly_mul(poly_mul(e[0][perms[p][0]], e[1][perms[p][1]]), e[2][perms[p][2]]);
    for (int i = 0; i < 7; ++i) det[i] = p < 3 ? det[i] + term[i] : det[i] - term[i];
  }
  return det;
}

inline bool is_positive(double v) { return v > 0.0; }
inline bool is_positive(const interval::Interval& v) { return v.positive(); }
inline bool is_zero(double v) { return v == 0.0; }
inline bool is_zero(const interval::Interval& v) { return v.lo == 0.0 && v.hi == 0.0; }
/// A Dual (interval_dual.hpp) is zero when its value and every derivative are: a structural
/// zero of the polynomial matrix, as for the point and interval evaluations.
template <class D, class = decltype(std::declval<const D&>().d)>
bool is_zero(const D& v) {
  if (!is_zero(v.v)) return false;
  for (int i = 0; i < v.n; ++i)
    if (!is_zero(v.d[i])) return false;
  return true;
}

/// A polynomial of any degree, c[0] + c[1] s + ...: the closed loop of a controller with a
/// state of its own has degree 6 + nz.
template <class T>
using PolyN = std::vector<T>;

template <class T>
PolyN<T> poly_mul(const PolyN<T>& a, const PolyN<T>& b) {
  PolyN<T> c(a.size() + b.size() - 1, T(0.0));
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

/// det of a square matrix of polynomials by Laplace expansion along the first row (exact zero
/// entries skipped: the mass matrix's off-diagonal yaw entries, a compensator's zeros).
template <class T>
PolyN<T> poly_det(const std::vector<std::vector<PolyN<T>>>& m) {
  const size_t n = m.size();
  if (n == 1) return m[0][0];
  PolyN<T> det(1, T(0.0));
  for (size_t col = 0; col < n; ++col) {
    bool zero = true;
    for (const T& c : m[0][col]) zero = zero && is_zero(c);
    if (zero) continue;
    std::vector<std::vector<PolyN<T>>> minor(n - 1);
    for (size_t i = 1; i < n; ++i)
      for (size_t j = 0; j < n; ++j)
        if (j != col) minor[i - 1].push_back(m[i][j]);
    const PolyN<T> term = poly_mul(m[0][col], poly_det(minor));
    if (det.size() < term.size()) det.resize(term.size(), T(0.0));
    for (size_t i = 0; i < term.size(); ++i) det[i] = col % 2 == 0 ? det[i] + term[i] : det[i] - term[i];
  }
  return det;
}

/// det(mass) det(s I - A_cl) for the loop closed through a compensator reading the state
/// (C_m = I, D_m = 0): z' = A_c z + B_c x, u = -(D x + C z). The (3 + nz) square polynomial
/// matrix of mass q'' = force x + input u and s z = A_c z + B_c x on (q, z):
///   [[mass s^2 - s N1 - N0, input C], [-(B_c,q + s B_c,qd), s I - A_c]]
/// (N0, N1 the rows of force - input D on q and on its rates, as characteristic_polynomial's).
/// Its determinant is det(mass) det(s I - A_cl) (eliminate the rates as there), degree 6 + nz,
/// the leading coefficient det(mass) > 0; no division keeps interval enclosures tight.
template <class T>
PolyN<T> closed_loop_polynomial(const UprightEquations<T>& eq, const Eigen::MatrixXd& Ac,
                                const Eigen::MatrixXd& Bc, const Eigen::MatrixXd& Cc,
                                const Eigen::MatrixXd& Dc) {
  const int q[3] = {kS, kPitch, kHeading}, qd[3] = {kV, kPitchRate, kHeadingRate};
  const auto nz = static_cast<size_t>(Ac.rows());
  auto closed = [&](int row, int col) {
    return eq.force[row][col] - (eq.input[row][0] * T(Dc(0, col)) + eq.input[row][1] * T(Dc(1, col)));
  };
  std::vector<std::vector<PolyN<T>>> m(3 + nz, std::vector<PolyN<T>>(3 + nz, PolyN<T>(1, T(0.0))));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i][j] = {-closed(i, q[j]), -closed(i, qd[j]), eq.mass[i][j]};
    for (size_t k = 0; k < nz; ++k)
      m[i][3 + k] = {eq.input[i][0] * T(Cc(0, k)) + eq.input[i][1] * T(Cc(1, k))};
  }
  for (size_t k = 0; k < nz; ++k) {
    for (int j = 0; j < 3; ++j) m[3 + k][j] = {T(-Bc(k, q[j])), T(-Bc(k, qd[j]))};
    for (size_t l = 0; l < nz; ++l) m[3 + k][3 + l] = {T(-Ac(k, l)), T(k == l ? 1.0 : 0.0)};
  }
  return poly_det(m);
}

/// Routh-Hurwitz: every root of c (degree n = c.size() - 1, c[n] > 0) has a negative real
/// part iff the first column of the Routh array is positive. For intervals: proven for every
/// polynomial inside when each enclosed entry is positive; false means "not proven".
template <class T>
bool routh_stable(const PolyN<T>& c) {
  const int degree = static_cast<int>(c.size()) - 1, width = degree / 2 + 1;
  PolyN<T> upper(width, T(0.0)), lower(width, T(0.0));
  for (int i = 0; i < width; ++i) {
    if (degree - 2 * i >= 0) upper[i] = c[degree - 2 * i];
    if (degree - 1 - 2 * i >= 0) lower[i] = c[degree - 1 - 2 * i];
  }
  if (!is_positive(upper[0])) return false;
  for (int row = 1; row <= degree; ++row) {
    if (!is_positive(lower[0])) return false;
    PolyN<T> next(width, T(0.0));
    for (int j = 0; j + 1 < width; ++j)
      next[j] = (lower[0] * upper[j + 1] - upper[0] * lower[j + 1]) / lower[0];
    upper = lower;
    lower = next;
  }
  return true;
}

template <class T>
bool routh_stable(const Poly<T>& c) {
  return routh_stable(PolyN<T>(c.begin(), c.end()));
}

/// Kharitonov's theorem: every polynomial with coefficients c_i in [l_i, u_i] (leading > 0) is
/// Hurwitz iff its four Kharitonov polynomials are; each is tested by the interval Routh
/// array on its point coefficients, so the rounding of the test itself is enclosed too.
/// Sufficient for the enclosed family: the true coefficients (correlated) are a subset.
inline bool kharitonov_stable(const PolyN<interval::Interval>& c) {
  if (!c.back().positive()) return false;
  // Patterns by i mod 4: K1 (l, l, u, u), K2 (u, u, l, l), K3 (l, u, u, l), K4 (u, l, l, u).
  const bool use_upper[4][4] = {{false, false, true, true},
                                {true, true, false, false},
                                {false, true, true, false},
                                {true, false, false, true}};
  for (const auto& pattern : use_upper) {
    PolyN<interval::Interval> k(c.size());
    for (size_t i = 0; i < c.size(); ++i)
      k[i] = interval::Interval(pattern[i % 4] ? c[i].hi : c[i].lo);
    if (!routh_stable(k)) return false;
  }
  return true;
}

inline bool kharitonov_stable(const Poly<interval::Interval>& c) {
  return kharitonov_stable(PolyN<interval::Interval>(c.begin(), c.end()));
}

}  // namespace twip::robust
