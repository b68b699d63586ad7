// Redesign at a longer τsc bound (5): the lengthened spec fits the larger z_k (10).
#include <gtest/gtest.h>

#include <algorithm>

#include "paper_test_data.h"

namespace twin::control {
namespace {

std::vector<double> SortedMagnitudes(const Eigen::VectorXcd& v) {
  std::vector<double> out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(std::abs(v(i)));
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Design, ALongerDelayBoundKeepsThePolesAndAddsDeadbeatInputs) {
  DesignSpec spec = testing::NipvssSpec();  // N1 = 2, m = 1, dim z = 8
  std::vector<double> want = SortedMagnitudes(DesignController(spec).closed_loop_eigenvalues);
  ASSERT_TRUE(LengthenDelayBound(spec, 5));
  EXPECT_EQ(spec.sampling.N1, 5);
  const Design d = DesignController(spec);
  EXPECT_EQ(d.K.cols(), 11);
  EXPECT_EQ(d.K_d.size(), 6u);
  want.insert(want.begin(), 3, 0.0);  // the three added input states, placed at z = 0
  const std::vector<double> got = SortedMagnitudes(d.closed_loop_eigenvalues);
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-4) << "eigenvalue " << i;
  EXPECT_FALSE(LengthenDelayBound(spec, 4)) << "a shorter bound changes nothing";
  EXPECT_EQ(spec.sampling.N1, 5);
}

TEST(Design, ALongerDelayBoundPadsTheWeightsOfDlqrAndHinf) {
  for (GainMethod method : {GainMethod::kDlqr, GainMethod::kHinf}) {
    DesignSpec spec = testing::NipvssSpec();
    spec.controller.method = method;
    spec.controller.Q = Matrix::Zero(8, 8);
    spec.controller.Q.diagonal().head(4) << 1, 10, 0, 0;
    spec.controller.R = Matrix::Identity(1, 1);
    ASSERT_TRUE(LengthenDelayBound(spec, 4));
    ASSERT_EQ(spec.controller.Q.rows(), 10);
    EXPECT_EQ(spec.controller.Q.topLeftCorner(4, 4).diagonal(), Eigen::Vector4d(1, 10, 0, 0));
    EXPECT_EQ(spec.controller.Q.bottomRows(6).norm(), 0.0);
    const Design d = DesignController(spec);
    EXPECT_EQ(d.K.cols(), 10);
    EXPECT_LT(SortedMagnitudes(d.closed_loop_eigenvalues).back(), 1.0) << "Schur";
  }
}

TEST(Design, AFixedGainKeepsItsDelayBound) {
  DesignSpec spec = testing::Section6Spec();
  EXPECT_FALSE(LengthenDelayBound(spec, 6));
  EXPECT_EQ(spec.sampling.N1, 3);
}

}  // namespace
}  // namespace twin::control
