#pragma once
/// @file Control-design layer: rank tests, pole placement, Lyapunov and LQR, as free functions
/// over Eigen matrices. Placement, Lyapunov and Riccati equations are solved by SLICOT
/// (SB01BD, SB03MD, SB02OD); nothing here is a hand-written solver.
///
/// Sign convention everywhere: state feedback u = -K x, so the closed loop is A - B K
/// (SLICOT's SB01BD computes F for A + B F; this layer returns K = -F).
///
/// Errors: std::invalid_argument for inputs that violate a documented precondition (sizes,
/// symmetry, definiteness, conjugate pairs, controllability, block structure);
/// std::runtime_error, naming the SLICOT routine and the meaning of its INFO code, when the
/// numerical routine itself fails.
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace twip {

/// Rank of the controllability matrix [B, A B, ..., A^(n-1) B], by SVD.
/// @param[in] A   State matrix (dim n x n).
/// @param[in] B   Input matrix (dim n x m).
/// @param[in] tol Singular values <= tol count as zero; tol < 0 selects the default
///                tol = n * eps * sigma_max, with eps = DBL_EPSILON and sigma_max the largest
///                singular value of the controllability matrix.
/// @return rank in [0, n]; n means (A, B) is controllable. The Krylov matrix is badly scaled
///         for large n or widely spread eigenvalues, so treat this as a diagnostic; place()
///         relies on SB01BD's orthogonal controllability test instead.
/// @throws std::invalid_argument if A is not square or B has not n rows.
int controllability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol = -1);

/// Rank of the observability matrix [C; C A; ...; C A^(n-1)], by SVD (dual of
/// controllability_rank(A^T, C^T)).
/// @param[in] A   State matrix (dim n x n).
/// @param[in] C   Output matrix (dim p x n).
/// @param[in] tol As in controllability_rank(); default n * eps * sigma_max.
/// @return rank in [0, n]; n means (C, A) is observable.
/// @throws std::invalid_argument if A is not square or C has not n columns.
int observability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double tol = -1);

/// Pole placement by state feedback (SLICOT SB01BD, Varga's Schur method): K with
/// eig(A - B K) = poles, for the control law u = -K x.
/// For m = 1 the gain is unique; for m > 1 SB01BD picks one of the many solutions (it
/// minimizes the norm of each rank-1/rank-2 update), not a robust (Kautsky-Nichols) one.
/// @param[in] A     State matrix (dim n x n).
/// @param[in] B     Input matrix (dim n x m), m >= 1.
/// @param[in] poles Desired closed-loop eigenvalues (dim n). Non-real poles must come in
///                  exact complex-conjugate pairs (relative mismatch <= 1e-10, any order);
///                  imaginary parts below that tolerance are treated as zero.
/// @return K (dim m x n).
/// @throws std::invalid_argument on wrong sizes, a non-real pole without its conjugate, or an
///         (A, B) pair that SB01BD finds uncontrollable (some eigenvalue cannot be moved).
/// @throws std::runtime_error if SB01BD fails numerically (Schur form / reordering).
/// SB01BD's IWARN (steps with ||F_i|| > 100 ||A|| / ||B||, a large-gain warning) is not
/// reported: fast poles legitimately need large gains. For m > 1 the closed loop can be very
/// non-normal (eigenvalue condition numbers ~4e6 on the robot), so check ||K|| before use.
Eigen::MatrixXd place(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                      const Eigen::VectorXcd& poles);

/// Solution of the continuous Lyapunov equation M^T P + P M = -Q (paper eq. (3.9)).
struct LyapunovResult {
  Eigen::MatrixXd P;           ///< symmetric solution (dim n x n), symmetrized
  /// Verdict "P is positive definite": smallest eigenvalue of P > n * eps * max |eig(P)|.
  /// For symmetric positive definite Q this holds exactly when M is Hurwitz (Lyapunov).
  bool positive_definite = false;
  /// ||M^T P + P M + Q||_F / ||Q||_F of the returned P (0 if Q = 0).
  double relative_residual = 0.0;
  Eigen::VectorXd eigenvalues;  ///< eigenvalues of P, ascending (dim n)
};

/// Solves M^T P + P M = -Q with SLICOT SB03MD (DICO = 'C', Bartels-Stewart on the real Schur
/// form of M) and judges whether P is positive definite.
/// @param[in] M Closed-loop matrix, e.g. A - B K (dim n x n).
/// @param[in] Q Symmetric right-hand side (dim n x n); positive definite for the stability
///              test of the paper. Symmetry is required to relative 1e-10 (of max |Q_ij|);
///              the symmetric part is used.
/// @return P, the verdict, the residual and the eigenvalues of P.
/// @throws std::invalid_argument on wrong sizes or non-symmetric Q.
/// @throws std::runtime_error if SB03MD fails, in particular INFO = n+1: M and -M^T have
///         (nearly) common eigenvalues (lambda_i + lambda_j ~ 0), so P is not unique.
LyapunovResult lyap(const Eigen::MatrixXd& M, const Eigen::MatrixXd& Q);

/// Solves the discrete Lyapunov (Stein) equation M^T P M - P = -Q with SLICOT SB03MD
/// (DICO = 'D'); for symmetric positive definite Q, P is positive definite exactly when M is
/// Schur stable (every |eig| < 1). Arguments, verdict and errors as lyap's;
/// relative_residual is ||M^T P M - P + Q||_F / ||Q||_F. The runtime_error's INFO = n+1 is
/// lambda_i lambda_j ~ 1.
LyapunovResult dlyap(const Eigen::MatrixXd& M, const Eigen::MatrixXd& Q);

/// Continuous-time LQR design.
struct LqrResult {
  Eigen::MatrixXd K;                  ///< optimal gain R^-1 B^T P (dim m x n), u = -K x
  Eigen::MatrixXd P;                  ///< stabilizing Riccati solution (dim n x n), symmetric
  Eigen::VectorXcd closed_loop_poles; ///< eig(A - B K) as returned by SB02OD (dim n)
};

/// Infinite-horizon LQR for x' = A x + B u, cost integral of x^T Q x + u^T R u: solves the
/// continuous algebraic Riccati equation A^T P + P A - P B R^-1 B^T P + Q = 0 for its
/// stabilizing solution with SLICOT SB02OD (JOBB = 'B': B and R given, no explicit R^-1), then
/// K = R^-1 B^T P.
/// @param[in] A State matrix (dim n x n).
/// @param[in] B Input matrix (dim n x m).
/// @param[in] Q State weight (dim n x n), symmetric positive semi-definite.
/// @param[in] R Input weight (dim m x m), symmetric positive definite.
/// Symmetry is required to relative 1e-10; definiteness is judged on eigenvalues with a
/// tolerance n * eps * max |eig|. (A, B) must be stabilizable and (Q, A) detectable.
/// @return K, P and the closed-loop poles.
/// @throws std::invalid_argument on wrong sizes, non-symmetric or indefinite weights.
/// @throws std::runtime_error if SB02OD fails (e.g. Hamiltonian eigenvalues on the imaginary
///         axis when (A, B) is not stabilizable or (Q, A) not detectable) or if the computed
///         closed loop is not Hurwitz.
LqrResult lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
              const Eigen::MatrixXd& R);

/// Steady-state discrete Kalman filter of x[k+1] = Phi x[k] + Gamma u[k] + w[k],
/// m[k] = C x[k] + D u + v[k], w ~ N(0, W), v ~ N(0, V) white and independent.
struct KalmanResult {
  Eigen::MatrixXd P;  ///< a priori error covariance E[(x - x_k|k-1)(...)^T] (n x n), symmetric
  Eigen::MatrixXd M;  ///< update gain P C^T (C P C^T + V)^-1 (n x p): x_k|k = x_k|k-1 + M e_k
  Eigen::MatrixXd L;  ///< predictor gain Phi M (n x p): x_k+1|k = Phi x_k|k-1 + Gamma u + L e_k
  Eigen::VectorXcd estimator_poles;  ///< eig(Phi - L C) (dim n), inside the unit circle
};

/// The filter's Riccati equation P = Phi P Phi^T - Phi P C^T (C P C^T + V)^-1 C P Phi^T + W,
/// solved with SLICOT SB02OD (DICO = 'D', the dual LQR problem (Phi^T, C^T, W, V)); then M, L.
/// @param[in] Phi (n x n), C (p x n), W (n x n) symmetric positive semi-definite, V (p x p)
///            symmetric positive definite; symmetry and definiteness checked as in lqr().
/// @throws std::invalid_argument on wrong sizes or weights; std::runtime_error if SB02OD fails
///         or Phi - L C is not stable ((C, Phi) not detectable, (Phi, W) not stabilizable).
KalmanResult discrete_kalman(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& C,
                             const Eigen::MatrixXd& W, const Eigen::MatrixXd& V);

/// Decoupled pole placement for the canonical 6-state / 2-input robot model
/// (state [s, v, pitch, pitch_rate, heading, heading_rate], inputs [V_R, V_L]).
///
/// At upright rest the linearization separates into a "balance" quartet (states 0-3) driven by
/// the sum of the voltages and a "heading" pair (states 4-5) driven by their difference:
/// A is block diagonal, the balance rows of B have equal columns and the heading rows opposite
/// columns. With w = [V_sum, V_diff], V_R = (V_sum + V_diff)/2, V_L = (V_sum - V_diff)/2, each
/// block is single-input, so its placement is unique (SB01BD again): K_bal (1 x 4) places
/// balance_poles for (A_bal, b_sum), b_sum = (B_bal(:,V_R) + B_bal(:,V_L))/2, and K_head
/// (1 x 2) places heading_poles for (A_head, b_diff), b_diff = (B_head(:,V_R) -
/// B_head(:,V_L))/2. The voltage gain is K = T [K_bal 0; 0 K_head] with
/// T = [1/2 1/2; 1/2 -1/2] (u = T w), i.e.
///   row V_R = [ K_bal/2,  K_head/2 ],   row V_L = [ K_bal/2, -K_head/2 ].
/// Why not place() on the full model: SB01BD assigns each pole to the nearest open-loop mode,
/// so the split is not the user's choice. On the robot model with the paper's poles
/// [-1 -9 -50 -80 -100 -150] it puts -1, -9 on the heading pair and the fast four on balance,
/// ||K|| ~ 1.7e7 V per unit state; the split heading = {-100, -150} gives ||K|| ~ 1.7e4.
/// pole_splits() lists every choice.
///
/// @param[in] A             State matrix (dim 6 x 6), block diagonal (0-3 | 4-5).
/// @param[in] B             Input matrix (dim 6 x 2) with the sum/difference structure.
/// @param[in] balance_poles Closed-loop poles of the balance quartet (dim 4), conjugate-closed.
/// @param[in] heading_poles Closed-loop poles of the heading pair (dim 2), conjugate-closed.
/// @return K (dim 2 x 6), rows V_R, V_L, with eig(A - B K) = balance_poles U heading_poles.
/// @throws std::invalid_argument on wrong sizes, on an entry that breaks the structure (checked
///         to relative 1e-9 of the largest |A_ij|, resp. |B_ij|; the message names the entry),
///         on non-conjugate poles, or if a block is uncontrollable.
Eigen::MatrixXd place_decoupled(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::VectorXcd& balance_poles,
                                const Eigen::VectorXcd& heading_poles);

/// All ways to split six closed-loop poles into (4 balance, 2 heading), for place_decoupled().
/// Each side must be closed under conjugation (a non-real pole and its conjugate land on the
/// same side); splits that are equal as multisets (repeated poles) are listed once. Poles in
/// each side keep their input order. 15 splits for six distinct real poles.
/// @param[in] six_poles Candidate poles (dim 6), conjugate-closed as in place().
/// @return list of (balance poles (dim 4), heading poles (dim 2)).
/// @throws std::invalid_argument if six_poles has not 6 entries or a non-real pole lacks its
///         conjugate.
std::vector<std::pair<Eigen::VectorXcd, Eigen::VectorXcd>> pole_splits(
    const Eigen::VectorXcd& six_poles);

/// Exact zero-order-hold discretization of x' = A x + B u over a period T:
/// x[k+1] = Phi x[k] + Gamma u[k], with [[Phi, Gamma], [0, I]] = exp([[A, B], [0, 0]] T).
struct Discretization {
  Eigen::MatrixXd Phi;    ///< n x n
  Eigen::MatrixXd Gamma;  ///< n x m
};
/// @param[in] A (n x n), B (n x m), T > 0 (s). @throws std::invalid_argument on bad sizes/T.
Discretization discretize_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T);

/// The slowest closed-loop rate (1/s) of u = -K x: max Re eig(A - B K) for continuous control
/// (T = 0), max log|eig(Phi - Gamma K)| / T for a zero-order hold of period T > 0. Negative
/// means the linear loop decays. @param[in] A (n x n), B (n x m), K (m x n), T >= 0 (s).
double closed_loop_rate(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& K, double T);

}  // namespace twip
