// The controllers' input log: it forgets what no update can read again, and the
// controllers give the same inputs, bit for bit, as with a log that keeps everything.
#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <stdexcept>

#include "control/controller.h"
#include "paper_test_data.h"

namespace twin::control {
namespace {

TEST(InputLog, ForgetsInBatchesAndNamesWhatIsGone) {
  InputLog log(2);
  for (int i = 0; i < 10; ++i) log.Push((Vector(2) << i, -i).finished());
  log.ForgetBefore(4);  // 4 may go, 6 must stay: not yet
  EXPECT_EQ(log.stored(), 10);
  log.ForgetBefore(6);  // 6 may go, 4 stay
  EXPECT_EQ(log.stored(), 4);
  EXPECT_EQ(log.size(), 10);
  EXPECT_EQ(log.At(6), (Vector(2) << 6, -6).finished());
  EXPECT_EQ(log.At(9), (Vector(2) << 9, -9).finished());
  EXPECT_EQ(log.At(-1), Vector::Zero(2));
  EXPECT_THROW(log.At(5), std::out_of_range);
  EXPECT_THROW(log.At(10), std::out_of_range);
  log.ForgetBefore(100);  // never past what was pushed
  EXPECT_EQ(log.size(), 10);
  EXPECT_EQ(log.stored(), 0);
}

// Measurements that arrive late, out of step and with long gaps, as the network delivers
// them: the controller's inputs against the same law reading a log that forgets nothing.
void ExpectSameInputsAsAFullLog(const DesignSpec& spec) {
  const Design design = DesignController(spec);
  const Eigen::Index n = design.ext.n;
  const int N1 = spec.sampling.N1;
  for (const ControllerInfo& info : Controllers()) {
    if (info.needs_baseline) continue;
    SCOPED_TRACE(info.name);
    SampledController controller = MakeController(info.name, design, N1);
    const std::unique_ptr<ControllerLaw> law = info.make(design);
    InputLog full(static_cast<int>(design.ext.m));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal;
    std::optional<Measurement> newest;
    std::int64_t max_d = 0;
    constexpr std::int64_t kUpdates = 20000;
    for (std::int64_t k = 0; k < kUpdates; ++k) {
      // a gap of 60 updates every 1000; otherwise often a newer measurement, up to N1 + 4 old
      const bool gap = k % 1000 >= 940;
      if (!gap && k > 0 && unit(rng) < 0.6) {
        const std::int64_t j =
            std::max<std::int64_t>(newest ? newest->k + 1 : 0, k - 1 - static_cast<std::int64_t>(unit(rng) * (N1 + 5)));
        if (j <= k - 1) newest = Measurement{j, Vector::NullaryExpr(n, [&] { return normal(rng); })};
      }
      const ControlUpdate got = controller.Update(k, newest ? &*newest : nullptr);
      Vector want = Vector::Zero(design.ext.m);
      if (newest) {
        const int d = static_cast<int>(k - 1 - newest->k);
        max_d = std::max<std::int64_t>(max_d, d);
        want = law->Compute(k, d, newest->x, full).u;
      }
      full.Push(want);
      ASSERT_EQ(got.u, want) << "at k = " << k;
    }
    EXPECT_GE(max_d, 60);
    // what it holds is bounded by the oldest input an update may read, not by the run
    EXPECT_LE(controller.log().stored(), 2 * (max_d + 1 + Lookback(design.ext)));
    EXPECT_EQ(controller.log().size(), kUpdates);
  }
}

TEST(SampledController, ForgettingInputsChangesNoInput) {
  ExpectSameInputsAsAFullLog(testing::NipvssSpec());
  ExpectSameInputsAsAFullLog(testing::Section6Spec());
}

// A receiver that accepts packets out of order (accept_all) gives measurements older
// than one used before: with Retain told the oldest that may still come, the inputs are
// the full log's; without it, one older than the inputs held is answered with the newest
// used, and counted.
TEST(SampledController, MeasurementsOutOfOrderAreUsedWhileRetained) {
  const Design design = DesignController(testing::NipvssSpec());
  const Eigen::Index n = design.ext.n;
  const int N1 = testing::NipvssSpec().sampling.N1;
  const std::unique_ptr<ControllerLaw> law = Controllers().front().make(design);
  SampledController retained = MakeController(Controllers().front().name, design, N1);
  SampledController forgetting = MakeController(Controllers().front().name, design, N1);
  InputLog full(static_cast<int>(design.ext.m)), full_forgetting(static_cast<int>(design.ext.m));
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  constexpr std::int64_t kAge = 12;  // up to 12 periods old, in any order
  std::optional<Measurement> newest_used;
  full.Push(retained.Update(0, nullptr).u);
  full_forgetting.Push(forgetting.Update(0, nullptr).u);
  for (std::int64_t k = 1; k < 5000; ++k) {
    const std::int64_t j = std::max<std::int64_t>(0, k - 1 - static_cast<std::int64_t>(rng() % kAge));
    const Measurement m{j, Vector::NullaryExpr(n, [&] { return normal(rng); })};
    retained.Retain(std::max<std::int64_t>(0, k - kAge));
    const ControlUpdate got = retained.Update(k, &m);
    const Vector want = law->Compute(k, static_cast<int>(k - 1 - j), m.x, full).u;
    full.Push(want);
    ASSERT_EQ(got.u, want) << "at k = " << k;
    // without Retain: a measurement too old for the inputs held gives the newest used's u
    const std::int64_t too_old = forgetting.updates_too_old();
    const ControlUpdate other = forgetting.Update(k, &m);
    const bool replaced = forgetting.updates_too_old() > too_old;
    if (replaced) {
      EXPECT_LT(j, newest_used->k);
    }
    const Measurement& used = replaced ? *newest_used : m;
    const Vector want_other = law->Compute(k, static_cast<int>(k - 1 - used.k), used.x, full_forgetting).u;
    full_forgetting.Push(want_other);
    ASSERT_EQ(other.u, want_other) << "at k = " << k;
    if (!newest_used || j >= newest_used->k) newest_used = m;
  }
  EXPECT_LE(retained.log().stored(), 2 * (kAge + 1 + Lookback(design.ext)));
  EXPECT_GT(forgetting.updates_too_old(), 100);
  EXPECT_EQ(retained.updates_too_old(), 0);
}

}  // namespace
}  // namespace twin::control
