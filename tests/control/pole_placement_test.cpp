#include "control/pole_placement.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "control/linalg.h"

namespace twin::control {
namespace {

// the closest-match distance between two pole sets
double PoleSetDistance(Eigen::VectorXcd got, Poles want) {
  double worst = 0;
  for (Eigen::Index i = 0; i < got.size(); ++i) {
    auto best = std::min_element(want.begin(), want.end(),
                                 [&](auto a, auto b) { return std::abs(a - got(i)) < std::abs(b - got(i)); });
    worst = std::max(worst, std::abs(*best - got(i)));
    want.erase(best);
  }
  return worst;
}

class RandomPlacement : public ::testing::TestWithParam<int> {};

TEST_P(RandomPlacement, AssignsRequestedEigenvalues) {
  const int n = GetParam();
  std::mt19937 gen(1000 + n);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> radius(0.1, 0.9), angle(0.2, 2.5);
  for (int trial = 0; trial < 5; ++trial) {
    Matrix A(n, n), B(n, 1);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = normal(gen) / std::sqrt(n);
    for (int i = 0; i < n; ++i) B(i, 0) = normal(gen);
    Poles poles;
    while (static_cast<int>(poles.size()) + 2 <= n && poles.size() < 4) {
      const std::complex<double> p = std::polar(radius(gen), angle(gen));
      poles.push_back(p);
      poles.push_back(std::conj(p));
    }
    while (static_cast<int>(poles.size()) < n) poles.emplace_back(radius(gen) * (poles.size() % 2 ? 1 : -1), 0);
    ASSERT_TRUE(IsControllable(A, B));
    const Matrix K = PlacePoles(A, B, poles);
    const Eigen::VectorXcd eig = Eigenvalues(A + B * K);
    EXPECT_LT(PoleSetDistance(eig, poles), 1e-6) << "n = " << n << ", trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, RandomPlacement, ::testing::Values(1, 2, 3, 4, 6, 8, 10, 12));

TEST(PolePlacement, MultiInputAssignsEigenvalues) {
  std::mt19937 gen(3);
  std::normal_distribution<double> normal(0, 1);
  Matrix A(5, 5), B(5, 2);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = normal(gen) / 2;
  for (int i = 0; i < B.size(); ++i) B.data()[i] = normal(gen);
  const Poles poles{{0.1, 0}, {0.2, 0}, {-0.3, 0}, {0.4, 0.2}, {0.4, -0.2}};
  const Matrix K = PlacePoles(A, B, poles);
  EXPECT_EQ(K.rows(), 2);
  const Eigen::VectorXcd eig = Eigenvalues(A + B * K);
  EXPECT_LT(PoleSetDistance(eig, poles), 1e-8);
}

TEST(PolePlacement, UncontrollablePairIsAnError) {
  Matrix A = Matrix::Zero(3, 3);
  A.diagonal() << 0.5, 0.7, 0.9;
  Matrix B(3, 1);
  B << 1, 1, 0;  // the third mode is not reached
  EXPECT_FALSE(IsControllable(A, B));
  EXPECT_THROW(PlacePoles(A, B, {{0.1, 0}, {0.2, 0}, {0.3, 0}}), DesignError);
}

TEST(PolePlacement, BadPoleListsAreErrors) {
  Matrix A(2, 2), B(2, 1);
  A << 1, 1, 0, 1;
  B << 0, 1;
  EXPECT_THROW(PlacePoles(A, B, {{0.1, 0}}), DesignError);
  EXPECT_THROW(PlacePoles(A, B, {{0.1, 0.2}, {0.1, 0.3}}), DesignError);
}

}  // namespace
}  // namespace twin::control
