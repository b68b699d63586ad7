#include "network/delay_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "network/trace_io.h"

namespace twin::network {
namespace {

struct Moments {
  double mean = 0, var = 0;
};

Moments Sample(const DelayModelConfig& c, int n = 100000) {
  auto model = MakeDelayModel(c);
  Rng rng(2024);
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double x = model->Draw(k, rng).delay_s;
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n;
  return {mean, sum2 / n - mean * mean};
}

// |sample - truth| within 5 standard errors; the variance's standard error uses
// the fourth moment bound var * sqrt(2/n) * kurtosis_factor
void ExpectMoments(const Moments& got, double mean, double var, double kurtosis_factor = 3.0, int n = 100000) {
  EXPECT_NEAR(got.mean, mean, 5 * std::sqrt(var / n));
  EXPECT_NEAR(got.var, var, 5 * var * std::sqrt(2.0 / n) * kurtosis_factor);
}

TEST(DelayModel, UniformMoments) {
  const DelayModelConfig c = UniformDelay{0.002, 0.009};
  ExpectMoments(Sample(c), 0.0055, 0.007 * 0.007 / 12, 1.0);
}

TEST(DelayModel, TruncatedNormalMoments) {
  const DelayModelConfig c = TruncatedNormalDelay{0.004, 0.003, 0.0, 0.007};
  const double mean = TruncatedNormalMean(0.004, 0.003, 0.0, 0.007);
  const double var = TruncatedNormalVariance(0.004, 0.003, 0.0, 0.007);
  EXPECT_LT(mean, 0.004);  // the lower cut is closer than the upper one
  ExpectMoments(Sample(c), mean, var, 1.0);
}

TEST(DelayModel, LogNormalMoments) {
  const DelayModelConfig c = LogNormalDelay{0.01, 0.004, 0.0, std::nullopt};
  ExpectMoments(Sample(c), 0.01, 0.004 * 0.004, 4.0);
}

TEST(DelayModel, PatternRepeatsByK) {
  const DelayModelConfig c = PatternDelay{{0.5, 2.0, 1.0, 0.7}};
  auto m = MakeDelayModel(c);
  Rng rng(1);
  EXPECT_EQ(m->Draw(5, rng).delay_s, 2.0);
  EXPECT_EQ(m->Draw(8, rng).delay_s, 0.5);
  EXPECT_EQ(m->Bounds().max_s, 2.0);
}

TEST(DelayModel, HistogramStaysInItsBinsWithTheirWeights) {
  const DelayModelConfig c = HistogramDelay{{0.0, 0.001, 0.005}, {3, 1}};
  auto m = MakeDelayModel(c);
  Rng rng(3);
  int first = 0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    const double x = m->Draw(k, rng).delay_s;
    ASSERT_GE(x, 0.0);
    ASSERT_LE(x, 0.005);
    first += x < 0.001;
  }
  EXPECT_NEAR(static_cast<double>(first) / n, 0.75, 5 * std::sqrt(0.75 * 0.25 / n));
}

TEST(DelayModel, BadParametersAreErrors) {
  EXPECT_THROW(MakeDelayModel(HistogramDelay{{0.0, 0.001}, {0}}), NetworkError);
  EXPECT_THROW(MakeDelayModel(PatternDelay{{0.1, -0.2}}), NetworkError);
  EXPECT_THROW(MakeDelayModel(TruncatedNormalDelay{0.0, 0.0, 0.0, 1.0}), NetworkError);
  EXPECT_THROW(MakeDelayModel(ReplayDelay{}), NetworkError);
}

TEST(TraceIo, MalformedRowsNameTheirLine) {
  const auto path = (std::filesystem::temp_directory_path() / "twin-bad-trace.csv").string();
  auto error_for = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      ReadTraceCsv(path, "sc");
    } catch (const NetworkError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_for("k,delay_s\n0,0.1\n1,abc\n").find(path + ":3: delay_s must be"), std::string::npos);
  EXPECT_NE(error_for("k,delay_s\n0,0.1\nx,0.2\n").find(path + ":3: k must be an integer"), std::string::npos);
  EXPECT_NE(error_for("k,delay_s\n0,-0.1\n").find(path + ":2: delay_s must be ≥ 0"), std::string::npos);
  // an infinite or huge delay is not a number of nanoseconds
  EXPECT_NE(error_for("k,delay_s\n0,inf\n").find(path + ":2: delay_s must be"), std::string::npos);
  EXPECT_NE(error_for("k,delay_s\n0,1e300\n").find(path + ":2: delay_s must be at most"), std::string::npos);
  EXPECT_NE(error_for("k,delay_s\n0,0.1\n0,0.2\n").find(path + ":3: packet k = 0 appears twice"), std::string::npos);
  EXPECT_NE(error_for("k,delay_s\n0,0.1,7\n").find(path + ":2: expected 2 columns"), std::string::npos);
  EXPECT_NE(error_for("time,delay\n").find(path + ":1: expected the header"), std::string::npos);
  EXPECT_NE(error_for("channel,k,delay_s\nca,0,0.1\n").find("no rows for channel 'sc'"), std::string::npos);
  const Trace ok = [&] {
    std::ofstream(path) << "k,delay_s\n0,0.000000001\n1,lost\n";
    return ReadTraceCsv(path, "sc");
  }();
  EXPECT_EQ(ok.at(0).delay_ns, 1);
  EXPECT_TRUE(ok.at(1).lost);
  std::filesystem::remove(path);
}

// a run holds the rows it replays, however long the file: the rows beyond are checked
TEST(TraceIo, RowsBeyondTheLastPacketAreCheckedNotKept) {
  const auto path = (std::filesystem::temp_directory_path() / "twin-long-trace.csv").string();
  {
    std::ofstream out(path);
    out << "k,delay_s\n";
    for (int k = 10000; k-- > 0;) out << k << ",0.00" << k % 10 << "\n";  // newest first
  }
  const Trace first = ReadTraceCsv(path, "sc", 49);
  ASSERT_EQ(first.size(), 50u);
  EXPECT_EQ(first.rbegin()->first, 49);
  EXPECT_EQ(first.at(7).delay_ns, 7'000'000);
  EXPECT_EQ(ReadTraceCsv(path, "sc").size(), 10000u);
  std::ofstream(path, std::ios::app) << "12000,soon\n";
  EXPECT_THROW(ReadTraceCsv(path, "sc", 49), NetworkError);
  std::ofstream(path) << "k,delay_s\n60,0.1\n";
  try {
    ReadTraceCsv(path, "sc", 49);
    ADD_FAILURE() << "read";
  } catch (const NetworkError& e) {
    EXPECT_NE(std::string(e.what()).find("no rows for channel 'sc' up to k = 49"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace twin::network
