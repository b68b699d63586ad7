// The per-pixel loops of every x86-64 level this CPU runs against the formulas of
// pixel_loops.h, evaluated here one pixel at a time, and the undistortion and the lens's
// remap against OpenCV's cv::undistortPoints and cv::remap: the same bits, pixel for pixel.
#include "vision/pixels/pixel_loops.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "vision/optics/calibration.h"

namespace twin::vision::pixels {
namespace {

// lengths around the vector widths (4, 8 and 16 floats) and a frame's row, and offsets
// that leave the arrays unaligned
constexpr std::size_t kLengths[] = {0, 1, 3, 15, 16, 17, 63, 659, 4099};
constexpr std::size_t kShifts[] = {0, 1, 5};
constexpr std::size_t kMax = 4099 + 5;

// the acA640-120gm's terms at a 3 ms exposure (sensor_model.h's defaults)
constexpr Terms kTerms{0.9f, 39.0f * 39.0f, 23000.0f, 0.178f, 32.0f};

// the code of charge e (pixel_loops.h), in std::min and std::max as sensor_model.h states it
int Code(float e) {
  const float saturated = std::min(e, kTerms.full_well);
  return static_cast<int>(std::max(0.0f, std::min(kTerms.k * saturated + kTerms.black + 0.5f, 4095.0f)));
}

float Mean(float photons, float gain, float offset) { return photons * gain + kTerms.dark_e + offset; }
float Sigma(float photons, float gain) { return std::sqrt(photons * gain + kTerms.dark_e + kTerms.dark2); }

struct Data {
  std::vector<float> photons, gain, offset, z, mean, sigma, under;
  std::vector<std::uint8_t> rgba;
  std::vector<std::uint16_t> depth;
};

Data MakeData() {
  // photons from dark to four times what fills the well, a PRNU of 5 % and a DSNU of
  // 10 e⁻ (wider than the camera's, to reach both clips), noise to ±5 σ
  std::mt19937 gen(7);
  std::uniform_real_distribution<float> photons(0.0f, 3.0e5f), unit(0.0f, 1.0f);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Data d;
  for (std::size_t i = 0; i < kMax; ++i) {
    d.photons.push_back(i % 7 == 0 ? 0.0f : photons(gen));
    d.gain.push_back(0.3f * (1.0f + 0.05f * normal(gen)));
    d.offset.push_back(10.0f * normal(gen));
    d.z.push_back(std::clamp(normal(gen) * 1.5f, -5.0f, 5.0f));
    d.mean.push_back(Mean(d.photons.back(), d.gain.back(), d.offset.back()));
    d.sigma.push_back(Sigma(d.photons.back(), d.gain.back()));
    d.under.push_back(unit(gen));
    for (int c = 0; c < 4; ++c) d.rgba.push_back(static_cast<std::uint8_t>(gen()));
    d.depth.push_back(i % 3 == 0 ? 0xFFFF : static_cast<std::uint16_t>(gen() % 0xFFFF));
  }
  return d;
}

template <class T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  // (an empty vector's data may be null, which memcmp must not be given)
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

TEST(PixelLoops, EveryLevelGivesThePerPixelFormulasBits) {
  const Data d = MakeData();
  int levels = 0;
  for (const Level level : kLevels) {
    if (!Runs(level)) {
      EXPECT_THROW(LoopsOf(level), std::invalid_argument);
      continue;
    }
    ++levels;
    const Table& loops = LoopsOf(level);
    for (const std::size_t n : kLengths) {
      for (const std::size_t s : kShifts) {
        SCOPED_TRACE(std::string(Name(level)) + ", n " + std::to_string(n) + ", shift " + std::to_string(s));
        for (const bool noise : {true, false}) {
          const float* z = noise ? d.z.data() + s : nullptr;
          std::vector<std::uint8_t> mono8(n), kept8(n), want8(n);
          std::vector<std::uint16_t> y12(n), kept12(n), want12(n);
          for (std::size_t p = 0; p < n; ++p) {
            const std::size_t i = p + s;
            float e = Mean(d.photons[i], d.gain[i], d.offset[i]);
            if (noise) e += Sigma(d.photons[i], d.gain[i]) * d.z[i];
            want12[p] = static_cast<std::uint16_t>(Code(e));
            want8[p] = static_cast<std::uint8_t>(Code(e) / 16);
          }
          loops.photons_to_mono8(n, d.photons.data() + s, d.gain.data() + s, d.offset.data() + s, z, kTerms,
                                 mono8.data());
          loops.photons_to_y12(n, d.photons.data() + s, d.gain.data() + s, d.offset.data() + s, z, kTerms, y12.data());
          loops.kept_to_mono8(n, d.mean.data() + s, d.sigma.data() + s, z, kTerms, kept8.data());
          loops.kept_to_y12(n, d.mean.data() + s, d.sigma.data() + s, z, kTerms, kept12.data());
          EXPECT_TRUE(SameBits(mono8, want8)) << "photons to Mono8, noise " << noise;
          EXPECT_TRUE(SameBits(kept12, want12)) << "kept terms to 12 bits, noise " << noise;
          EXPECT_TRUE(SameBits(y12, want12)) << "photons to 12 bits, noise " << noise;
          EXPECT_TRUE(SameBits(kept8, want8)) << "kept terms to Mono8, noise " << noise;
        }
        std::vector<float> mean(n), sigma(n);
        loops.keep(n, d.photons.data() + s, d.gain.data() + s, d.offset.data() + s, kTerms, mean.data(), sigma.data());
        EXPECT_TRUE(SameBits(mean, std::vector<float>(d.mean.begin() + s, d.mean.begin() + s + n)));
        EXPECT_TRUE(SameBits(sigma, std::vector<float>(d.sigma.begin() + s, d.sigma.begin() + s + n)));

        std::vector<float> acc(d.under.begin() + s, d.under.begin() + s + n), want_acc = acc;
        for (std::size_t p = 0; p < n; ++p) want_acc[p] += 0.37f * d.photons[p + s];
        loops.add_weighted(n, d.photons.data() + s, 0.37f, acc.data());
        EXPECT_TRUE(SameBits(acc, want_acc));

        std::vector<float> laid(n), want_laid(n);
        for (std::size_t p = 0; p < n; ++p) {
          const std::size_t i = p + s;
          want_laid[p] = d.depth[i] != 0xFFFF ? d.rgba[4 * i] * (1.0f / 255.0f) : d.under[i];
        }
        loops.lay_drawn(n, d.rgba.data() + 4 * s, d.depth.data() + s, d.under.data() + s, laid.data());
        EXPECT_TRUE(SameBits(laid, want_laid));
      }
    }
  }
  EXPECT_GE(levels, 1);
  EXPECT_TRUE(Runs(Widest()));
  EXPECT_EQ(&Loops(), &LoopsOf(Widest()));
}

// the data reach both ends of the codes and the saturation, or the test proves little
TEST(PixelLoops, TheTestDataReachTheClipsAndTheFullWell) {
  const Data d = MakeData();
  int zero = 0, top = 0, full = 0;
  for (std::size_t i = 0; i < kMax; ++i) {
    const float e = d.mean[i] + d.sigma[i] * d.z[i];
    zero += Code(e) == 0;
    top += Code(e) == 4095;
    full += e > kTerms.full_well;
  }
  EXPECT_GT(zero, 0);
  EXPECT_GT(top, 0);
  EXPECT_GT(full, top / 2);
}

// the lenses of the undistortion's test: the shipped camera's, the shipped calibration's
// and random ones, up to strong barrel and pincushion distortion
std::vector<Calibration> TestLenses() {
  std::vector<Calibration> lenses{
      Calibration::Ideal(CameraConfig{}),
      ReadCalibration(std::string(TWIN_SOURCE_DIR) + "/assets/calibration/acA640-120gm_4mm.yaml")};
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 6; ++i) {
    Calibration c;
    const double f = 700 + 200 * unit(gen);
    c.K = cv::Matx33d(f, 0, 329 + 10 * unit(gen), 0, f * (1 + 0.01 * unit(gen)), 246.5 + 10 * unit(gen), 0, 0, 1);
    c.D = {0.5 * unit(gen), 0.1 * unit(gen), 0.005 * unit(gen), 0.005 * unit(gen), 0.05 * unit(gen)};
    lenses.push_back(c);
  }
  return lenses;
}

// every pixel of a frame, the principal point, and points far outside it (where the
// radial factor turns negative or the iteration does not settle)
std::vector<cv::Point2d> TestPixels(const Calibration& c) {
  std::vector<cv::Point2d> px;
  for (int r = 0; r < CameraConfig::kHeightPx; ++r)
    for (int col = 0; col < CameraConfig::kWidthPx; ++col) px.emplace_back(col, r);
  px.emplace_back(c.K(0, 2), c.K(1, 2));
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> far(-3000.0, 3000.0);
  for (int i = 0; i < 4000; ++i) px.emplace_back(far(gen), far(gen));
  return px;
}

TEST(PixelLoops, EveryLevelUndistortsInOpenCVsBits) {
  int reset = 0;
  for (const Calibration& c : TestLenses()) {
    const std::vector<cv::Point2d> px = TestPixels(c);
    const Lens lens = c.lens();
    // the calibration's criteria, and a count that stops most points before they settle
    for (const int count : {Calibration::kUndistortIterations, 3}) {
      const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, count,
                                      Calibration::kUndistortEps_px);
      std::vector<cv::Point2d> want;
      cv::undistortPoints(px, want, c.K, c.D, cv::noArray(), cv::noArray(), criteria);
      for (const Level level : kLevels) {
        if (!Runs(level)) continue;
        SCOPED_TRACE(std::string(Name(level)) + ", k1 " + std::to_string(c.D[0]) + ", count " + std::to_string(count));
        const Table& loops = LoopsOf(level);
        std::vector<cv::Point2d> got(px.size());
        loops.undistort(px.size(), &px[0].x, lens, count, criteria.epsilon, &got[0].x);
        EXPECT_TRUE(SameBits(got, want));
        // lengths around the lanes (16), from an odd offset
        for (const long n : {0, 1, 15, 16, 17, 33}) {
          std::vector<cv::Point2d> part(static_cast<std::size_t>(n) + 1);
          loops.undistort(part.size() - 1, &px[3].x, lens, count, criteria.epsilon, &part[0].x);
          part.pop_back();
          EXPECT_TRUE(SameBits(part, std::vector<cv::Point2d>(want.begin() + 3, want.begin() + 3 + n))) << n;
        }
      }
      if (count < Calibration::kUndistortIterations) {
        // stopped early, the frame's corner is still off its pixel where the lens bends much
        if (std::abs(c.D[0]) > 0.1) {
          EXPECT_GT(std::abs(c.Distort(want[0]).x * c.K(0, 0) + c.K(0, 2) - px[0].x), 1e-6);
        }
        continue;
      }
      // an independent check of the frame's pixels: the lens maps each back onto its pixel
      for (std::size_t i = 0; i < px.size(); ++i) {
        const cv::Point2d d = c.Distort(want[i]);
        const double error = std::hypot(c.K(0, 0) * d.x + c.K(0, 2) - px[i].x, c.K(1, 1) * d.y + c.K(1, 2) - px[i].y);
        if (i < static_cast<std::size_t>(CameraConfig::kWidthPx) * CameraConfig::kHeightPx && std::abs(c.D[0]) < 0.2) {
          EXPECT_LT(error, 1e-9) << "pixel " << px[i];
        }
        // a radial factor that turned negative gave the distorted coordinates back
        const cv::Point2d given((px[i].x - c.K(0, 2)) / c.K(0, 0), (px[i].y - c.K(1, 2)) / c.K(1, 1));
        reset += cv::norm(want[i] - given) < 1e-12 && error > 1e-6;
      }
    }
  }
  EXPECT_GT(reset, 0);  // the far points reach that end
}

// the Hough votes against cvRound one point at a time: edge pixels' coordinates at the
// table's angles, half pixels at 0° (sums on .5: ties to even), points beyond int's
// range, and stored cells that take some of the points
TEST(PixelLoops, EveryLevelVotesAsCvRoundDoes) {
  std::mt19937 gen(11);
  std::uniform_int_distribution<int> px(-20, 700);
  std::vector<float> xs(kMax), ys(kMax);
  for (std::size_t i = 0; i < kMax; ++i) {
    xs[i] = static_cast<float>(px(gen)), ys[i] = static_cast<float>(px(gen));
    if (i % 7 == 3) xs[i] += 0.5f;
    if (i % 97 == 5) xs[i] = 3e9f;
  }
  struct Angle {
    float c, s;
    int first, width;
  };
  const Angle angles[] = {{1.0f, 0.0f, 100, 300},
                          {std::cos(0.7f), std::sin(0.7f), 200, 40},
                          {std::cos(2.9f), std::sin(2.9f), -400, 200},
                          {std::cos(1.5f), std::sin(1.5f), 0, 5}};
  int voted = 0, ties = 0;
  for (const Angle& a : angles) {
    for (const std::size_t n : kLengths) {
      for (const std::size_t shift : kShifts) {
        std::vector<int> want(static_cast<std::size_t>(a.width));
        for (std::size_t i = shift; i < shift + n; ++i) {
          const float sum = xs[i] * a.c + ys[i] * a.s;
          ties += sum - std::floor(sum) == 0.5f;
          const int k = static_cast<int>(static_cast<unsigned>(cvRound(sum)) - static_cast<unsigned>(a.first));
          if (k >= 0 && k < a.width) ++want[static_cast<std::size_t>(k)], ++voted;
        }
        for (const Level level : kLevels) {
          if (!Runs(level)) continue;
          std::vector<int> got(static_cast<std::size_t>(a.width));
          LoopsOf(level).hough_votes(n, xs.data() + shift, ys.data() + shift, a.c, a.s, a.first, a.width, got.data());
          EXPECT_EQ(got, want) << Name(level) << ", n " << n << ", shift " << shift << ", first " << a.first;
        }
      }
    }
  }
  EXPECT_GT(voted, 10000);
  EXPECT_GT(ties, 1000);
}

// cv::remap(INTER_LINEAR, BORDER_REPLICATE) and cv::multiply on a render whose rows are
// further apart than its width, at points inside it, on its edges and beyond them
// (where the taps are clipped), on whole and half 64ths of a pixel (where the fixed
// point's rounding ties)
TEST(PixelLoops, EveryLevelRemapsInOpenCVsBits) {
  std::mt19937 gen(7);
  cv::Mat wider(40, 80, CV_32F);
  cv::randu(wider, 0.0, 1.0);
  wider.row(3).setTo(0.0f);
  wider.at<float>(5, 7) = 1e4f;
  const cv::Mat src = wider(cv::Rect(0, 0, 60, 40));
  const int rows = 6, cols = static_cast<int>(kMax);
  cv::Mat map_u(rows, cols, CV_32F), map_v(rows, cols, CV_32F), gain(rows, cols, CV_32F);
  std::uniform_real_distribution<float> u(-4.0f, src.cols + 4.0f), v(-4.0f, src.rows + 4.0f), g(0.5f, 1.5f);
  std::uniform_int_distribution<int> tick(-4 * 64, (src.cols + 4) * 64);
  int clipped[4] = {0, 0, 0, 0};
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      float x = u(gen), y = v(gen);
      if (r % 3 == 1) x = static_cast<float>(tick(gen)) / 64.0f, y = static_cast<float>(tick(gen) % (44 * 64)) / 64.0f;
      map_u.at<float>(r, c) = x, map_v.at<float>(r, c) = y, gain.at<float>(r, c) = g(gen);
    }
  }
  cv::Mat want, xy, a;
  cv::remap(src, want, map_u, map_v, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::multiply(want, gain, want);
  cv::convertMaps(map_u, map_v, xy, a, CV_16SC2);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const cv::Vec2s p = xy.at<cv::Vec2s>(r, c);
      clipped[0] += p[0] < 0, clipped[1] += p[0] + 1 >= src.cols, clipped[2] += p[1] < 0,
          clipped[3] += p[1] + 1 >= src.rows;
    }
  }
  for (const int n : clipped) EXPECT_GT(n, 100);  // the taps are clipped on every side
  for (const Level level : kLevels) {
    if (!Runs(level)) continue;
    SCOPED_TRACE(Name(level));
    const Table& loops = LoopsOf(level);
    for (int r = 0; r < rows; ++r) {
      for (const std::size_t n : kLengths) {
        for (const std::size_t shift : kShifts) {
          std::vector<float> got(n);
          loops.remap_bilinear(n, xy.ptr<std::int16_t>(r) + 2 * shift, a.ptr<std::uint16_t>(r) + shift,
                               src.ptr<float>(), src.step1(), src.cols, src.rows, gain.ptr<float>(r) + shift,
                               got.data());
          const float* w = want.ptr<float>(r) + shift;
          EXPECT_TRUE(SameBits(got, std::vector<float>(w, w + n))) << "row " << r << ", " << n << " from " << shift;
        }
      }
    }
  }
}

}  // namespace
}  // namespace twin::vision::pixels
