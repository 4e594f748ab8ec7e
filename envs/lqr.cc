#include "envs/lqr.h"

#include <Eigen/LU>
#include <cmath>

namespace camx {

Eigen::MatrixXd dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                              const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd S = B.transpose() * X * B + R;
  return A.transpose() * X * A -
         A.transpose() * X * B * S.partialPivLu().solve(B.transpose() * X * A) + Q - X;
}

Result<Lqr> solve_dlqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                       const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != B.cols() ||
      R.cols() != B.cols())
    return Error{"LQR: the shapes of A, B, Q, R do not fit"};
  // SDA: A_k+1 = A_k W^-1 A_k, G_k+1 = G_k + A_k W^-1 G_k A_k', H_k+1 = H_k + A_k' H_k W^-1 A_k,
  // W = I + G_k H_k; H_k converges to X
  Eigen::MatrixXd Ak = A, G = B * R.partialPivLu().solve(B.transpose()), H = Q;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Lqr out;
  for (int k = 1; k <= 200; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + G * H);
    const Eigen::MatrixXd WA = W.solve(Ak), WG = W.solve(G);
    const Eigen::MatrixXd Hn = H + Ak.transpose() * H * WA;
    G = G + Ak * WG * Ak.transpose();
    Ak = Ak * WA;
    const double change = (Hn - H).cwiseAbs().maxCoeff() / std::max(1.0, Hn.cwiseAbs().maxCoeff());
    H = 0.5 * (Hn + Hn.transpose());
    out.iterations = k;
    if (!H.allFinite()) break;
    if (change < 1e-15) break;
  }
  if (!H.allFinite()) return Error{"LQR: the Riccati iteration diverged"};
  out.X = H;
  const Eigen::MatrixXd S = B.transpose() * H * B + R;
  out.K = S.partialPivLu().solve(B.transpose() * H * A);
  out.residual =
      dare_residual(A, B, Q, R, H).cwiseAbs().maxCoeff() / std::max(1.0, H.cwiseAbs().maxCoeff());
  if (!(out.residual < 1e-6)) return Error{"LQR: the Riccati iteration did not converge"};
  return out;
}

}  // namespace camx
