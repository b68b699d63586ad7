#include "control/extended_system.h"

#include <gtest/gtest.h>

#include <random>

#include "paper_test_data.h"

namespace twin::control {
namespace {

TEST(ExtendedSystem, ShapeFollowsEquation10) {
  const DesignSpec s = testing::Section6Spec();
  const Discretization d = Discretize(s.plant.A, s.plant.B, 0.8, 1.56, 2);
  const ExtendedSystem full = BuildExtendedSystem(d, 3, 2, false);
  EXPECT_EQ(full.history, 7);  // u_k .. u_{k-6}, as (86)
  EXPECT_EQ(full.dim(), 9);
  const ExtendedSystem shortened = BuildExtendedSystem(d, 3, 2, true);
  EXPECT_EQ(shortened.history, 6);
  // B1 multiplies u_{k-N2+1} = u_{k-1}, B2 multiplies u_{k-2}
  EXPECT_EQ((full.A.block(0, 2 + 1, 2, 1) - d.B1).norm(), 0.0);
  EXPECT_EQ((full.A.block(0, 2 + 2, 2, 1) - d.B2).norm(), 0.0);
  EXPECT_EQ(full.B(2, 0), 1.0);
  EXPECT_THROW(BuildExtendedSystem(d, 0, 2, false), DesignError);
}

// On the nominal plant the prediction is exact (Remark 3): simulate (9) with random
// inputs and predict x(s_k) from x(s_{k-d}).
TEST(ExtendedSystem, PredictionIsExactOnNominalPlant) {
  const DesignSpec s = testing::Section6Spec();
  const Discretization d = Discretize(s.plant.A, s.plant.B, 0.8, 1.56, 2);
  const ExtendedSystem ext = BuildExtendedSystem(d, 3, 2, false);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> uni(-1, 1);
  std::vector<Vector> x(40, Vector::Zero(2));
  std::vector<double> u(40);
  for (auto& v : u) v = uni(gen);
  x[0] << 3, -5;
  // u_k is indexed by k; x(s_{k+1}) = Abar x + B1 u_{k-1} + B2 u_{k-2}
  for (int k = 0; k + 1 < 40; ++k) {
    const double u1 = k >= 1 ? u[k - 1] : 0, u2 = k >= 2 ? u[k - 2] : 0;
    x[k + 1] = d.Abar * x[k] + d.B1 * u1 + d.B2 * u2;
  }
  const int k = 30;
  Vector history(ext.history);
  for (int i = 0; i < ext.history; ++i) history(i) = u[k - i];
  for (int dd = 0; dd <= 3; ++dd) {
    const Vector iterated = PredictState(d, ext, dd, x[k - dd], history);
    const PredictionMap map = Prediction(d, ext, dd);
    const Vector closed = map.Phi * x[k - dd] + map.Psi * history;
    EXPECT_LT((iterated - x[k]).norm(), 1e-12 * x[k].norm()) << "d = " << dd;
    EXPECT_LT((closed - x[k]).norm(), 1e-12 * x[k].norm()) << "d = " << dd;
  }
  EXPECT_THROW(Prediction(d, ext, 6), DesignError);
  // a longer input log predicts further than the extended state holds
  Vector log(12);
  for (int i = 0; i < 12; ++i) log(i) = u[k - i];
  EXPECT_LT((PredictState(d, ext, 9, x[k - 9], log) - x[k]).norm(), 1e-12 * x[k].norm());
  EXPECT_THROW(PredictState(d, ext, 10, x[k - 10], log), DesignError);
}

}  // namespace
}  // namespace twin::control
