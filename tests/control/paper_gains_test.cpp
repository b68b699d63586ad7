// The paper's printed numbers, recomputed from the plant, delays and poles.
#include <gtest/gtest.h>

#include <algorithm>

#include "control/riccati.h"
#include "paper_test_data.h"

namespace twin::control {
namespace {

void ExpectRowNear(const Matrix& got, std::initializer_list<double> want, double tol) {
  ASSERT_EQ(got.rows(), 1);
  ASSERT_EQ(got.cols(), static_cast<Eigen::Index>(want.size()));
  int j = 0;
  for (double w : want) {
    EXPECT_NEAR(got(0, j), w, tol) << "entry " << j << " of " << got;
    ++j;
  }
}

TEST(PaperGains, NipvssPolePlacementReproduces93And94) {
  const Design d = DesignController(testing::NipvssSpec());
  ExpectRowNear(d.K, {0.2959, -5.5002, 0.5043, -1.0435, 1.4770, -0.9802, 0.2888, -0.0325}, 0.005);
  ExpectRowNear(d.K_d[1], {0.2959, -6.1481, 0.5103, -1.1598, 1.4770, -1.0361, 0.2888, -0.0325}, 0.005);
}

TEST(PaperGains, NipvssClosedLoopEigenvaluesAreThePoles) {
  const DesignSpec spec = testing::NipvssSpec();
  const Design d = DesignController(spec);
  std::vector<double> got, want;
  for (Eigen::Index i = 0; i < d.closed_loop_eigenvalues.size(); ++i) {
    EXPECT_NEAR(d.closed_loop_eigenvalues(i).imag(), 0.0, 1e-6);
    got.push_back(d.closed_loop_eigenvalues(i).real());
  }
  for (const auto& p : spec.controller.poles) want.push_back(p.real());
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-6);
}

TEST(PaperGains, ContinuousLqrReproduces96) {
  const PlantModel p = testing::NipvssModel(29.4, 3.0);
  const Matrix Q = Vector((Vector(4) << 50, 230, 0, 0).finished()).asDiagonal();
  const Matrix R = Matrix::Constant(1, 1, 50);
  const LqrResult lqr = ContinuousLqr(p.A, p.B, Q, R);
  ExpectRowNear(lqr.K, {1.0, -25.5765, 1.7944, -4.7004}, 0.5e-4);
}

TEST(PaperGains, Section6DStepGainsReproduce88) {
  const Design d = DesignController(testing::Section6Spec());
  // (87) is itself rounded to 4 decimals; its rounding moves the derived entries by
  // up to ~0.6e-4, so "printed precision" here is one unit of the last printed digit
  ExpectRowNear(d.K_d[0], {0.3067, 0.0245, 0.7148, -0.2276, 0.0289, -0.0016, 0, 0, 0}, 0.0);
  ExpectRowNear(d.K_d[1], {0.1164, 0.1376, 0.7148, -0.2276, 0.029, -0.0002, 0, 0, 0}, 1e-4);
  ExpectRowNear(d.K_d[2], {0.0167, 0.1717, 0.7148, -0.2276, 0.029, 0, 0.0024, 0, 0}, 1e-4);
}

TEST(PaperGains, Section6Theta) {
  const Design d = DesignController(testing::Section6Spec());
  ASSERT_TRUE(d.bounds.has_value()) << d.bounds_error;
  EXPECT_NEAR(d.bounds->Theta, 0.3121, 0.5e-4);
  EXPECT_GT(d.bounds->Theta_eq57, d.bounds->Theta);
  std::cout << "Section VI: Theta = " << d.bounds->Theta << ", mu* = " << d.bounds->mu_star_s
            << " s, alpha = " << d.bounds->alpha << ", beta = " << d.bounds->beta
            << ", lambda_max(P) = " << d.bounds->lambda_max_P
            << "; with (57) as printed: Theta = " << d.bounds->Theta_eq57 << ", mu* = " << d.bounds->mu_star_eq57_s
            << " s\n";
}

}  // namespace
}  // namespace twin::control
