// Discrete-time LQR: the stabilising solution of the discrete algebraic Riccati equation
//   X = A'XA - A'XB (B'XB + R)^-1 B'XA + Q
// by the structure-preserving doubling algorithm (quadratic convergence), and the gain
//   K = (B'XB + R)^-1 B'XA.
#pragma once

#include <Eigen/Core>

#include "core/base/result.h"

namespace camx {

struct Lqr {
  Eigen::MatrixXd X, K;
  int iterations = 0;
  double residual = 0;  // max |DARE(X)| entry, relative to max(1, max |X|)
};

// A (n x n), B (n x m), Q (n x n) symmetric positive semi-definite, R (m x m) positive
// definite; an error when the iteration does not converge (not stabilisable / detectable).
Result<Lqr> solve_dlqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                       const Eigen::MatrixXd& R);

// the DARE's left side minus its right side at X
Eigen::MatrixXd dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                              const Eigen::MatrixXd& X);

}  // namespace camx
