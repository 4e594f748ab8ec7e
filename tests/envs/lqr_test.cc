#include "envs/lqr.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <sstream>

#include "test_util.h"

namespace camx {

namespace {

// the drone's hover linearisation (SPEC section 4), discretised with dt 0.01
void drone_system(Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(9, 9), b = Eigen::MatrixXd::Zero(9, 4);
  a(0, 3) = a(1, 4) = a(2, 5) = 1.0;
  a(3, 7) = -0.98;
  a(4, 6) = 0.98;
  b(5, 0) = -1.0;
  b(6, 1) = b(7, 2) = b(8, 3) = 1.0;
  A = Eigen::MatrixXd::Identity(9, 9) + 0.01 * a;
  B = 0.01 * b;
}

double spectral_radius(const Eigen::MatrixXd& M) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(M).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

TEST(Lqr, ScalarCaseHasTheClosedForm) {
  // x' = a x + b u, q = r = 1: X solves X = a^2 X - a^2 b^2 X^2 / (b^2 X + 1) + 1
  Eigen::MatrixXd A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
  A << 1.2;
  B << 0.5;
  Q << 1;
  R << 1;
  auto l = solve_dlqr(A, B, Q, R);
  ASSERT_TRUE(l.ok()) << l.error().message;
  // b^2 X^2 + (1 - a^2 - b^2) X - 1 = 0 (positive root)
  const double a = 1.2, b = 0.5, p = 1 - a * a - b * b;
  const double X = (-p + std::sqrt(p * p + 4 * b * b)) / (2 * b * b);
  EXPECT_NEAR(l->X(0, 0), X, 1e-10);
  EXPECT_NEAR(l->K(0, 0), b * X * a / (b * b * X + 1), 1e-10);
  EXPECT_LT(std::abs(a - b * l->K(0, 0)), 1.0);
}

TEST(Lqr, DroneGainStabilisesTheHoverAndSolvesTheRiccatiEquation) {
  Eigen::MatrixXd A, B;
  drone_system(A, B);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(9, 9), R = Eigen::MatrixXd::Identity(4, 4);
  auto l = solve_dlqr(A, B, Q, R);
  ASSERT_TRUE(l.ok()) << l.error().message;
  EXPECT_LT(dare_residual(A, B, Q, R, l->X).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(l->residual, 1e-9);
  EXPECT_LT(spectral_radius(A - B * l->K), 1.0);
  EXPECT_GT(spectral_radius(A), 0.999);  // the open loop is not stable: the gain matters
  // X is symmetric positive definite
  EXPECT_LT((l->X - l->X.transpose()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(l->X).eigenvalues().minCoeff(), 0.0);
  EXPECT_LT(l->iterations, 60);  // doubling converges quadratically
}

TEST(Lqr, DroneGainEqualsScipysSolveDiscreteAre) {
  std::string out;
  if (test::run("/usr/bin/python3 -c 'import scipy.linalg'", &out) != 0)
    GTEST_SKIP() << "python3-scipy is not installed (/usr/bin/python3 cannot import scipy); "
                    "this check compares the gain with scipy.linalg.solve_discrete_are";
  Eigen::MatrixXd A, B;
  drone_system(A, B);
  auto l = solve_dlqr(A, B, Eigen::MatrixXd::Identity(9, 9), Eigen::MatrixXd::Identity(4, 4));
  ASSERT_TRUE(l.ok());
  const std::string py =
      "import numpy as np, scipy.linalg as sl\n"
      "A = np.zeros((9, 9)); A[0,3] = A[1,4] = A[2,5] = 1; A[3,7] = -0.98; A[4,6] = 0.98\n"
      "B = np.zeros((9, 4)); B[5,0] = -1; B[6,1] = B[7,2] = B[8,3] = 1\n"
      "A = np.eye(9) + 0.01 * A; B = 0.01 * B\n"
      "X = sl.solve_discrete_are(A, B, np.eye(9), np.eye(4))\n"
      "K = np.linalg.solve(B.T @ X @ B + np.eye(4), B.T @ X @ A)\n"
      "print(' '.join('%.17g' % v for v in K.flatten()))\n";
  const std::string dir = test::temp_dir("lqr");
  std::ofstream(dir + "/k.py") << py;
  ASSERT_EQ(test::run("/usr/bin/python3 " + dir + "/k.py", &out), 0) << out;
  std::istringstream in(out);
  double worst = 0, scale = l->K.cwiseAbs().maxCoeff();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 9; ++c) {
      double v = 0;
      ASSERT_TRUE(in >> v) << out;
      worst = std::max(worst, std::abs(v - l->K(r, c)));
    }
  EXPECT_LT(worst, 1e-8 * scale) << out;
}

TEST(Lqr, BadShapesAreRefused) {
  auto l = solve_dlqr(Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(2, 1),
                      Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(1, 1));
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().message.find("shapes"), std::string::npos);
}

}  // namespace camx
