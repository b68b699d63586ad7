// The light and the EMVA 1288 sensor model against independent derivations: the
// photon count from radiance and étendue, the photon transfer and non-uniformities of
// EMVA 1288 measured as its standard measures them (pairs of frames), saturation, and
// the flicker of the light against a numerical integral.
#include <gtest/gtest.h>

#include <iostream>

#include <algorithm>

#include <cmath>
#include <numeric>
#include <random>

#include "vision/camera/camera_sensor.h"
#include "vision/optics/sensor_model.h"

#include "normals.h"

namespace twin::vision {
namespace {

constexpr int kW = CameraConfig::kWidthPx, kH = CameraConfig::kHeightPx;
constexpr size_t kN = static_cast<size_t>(kW) * kH;

std::vector<float> Normals(unsigned seed, size_t n = kN) { return testing::Normals(seed, n); }

TEST(Light, PhotonRateFromRadianceAndEtendue) {
  CameraConfig cam;
  LightConfig light;
  // a white Lambertian surface: radiance L = E/π; the lens's aperture seen from the pixel
  // is a cone of half-angle asin(1/(2N)), étendue A π sin², so P = T L A π sin²
  const double L = light.irradiance_w_m2 / M_PI;
  const double sin_half = 1.0 / (2.0 * cam.f_number);
  const double power_W = cam.lens_transmission * L * 5.6e-6 * 5.6e-6 * M_PI * sin_half * sin_half;
  const double photon_J = 6.62607015e-34 * 299792458.0 / 780e-9;
  EXPECT_NEAR(cam.PhotonRatePerPx(light), power_W / photon_J, 1e-9 * power_W / photon_J);
  // the default light fills about 85 % of the full well with white at 3 ms
  const double white_e = cam.PhotonRatePerPx(light) * cam.exposure_s * cam.sensor.quantum_efficiency;
  EXPECT_NEAR(white_e / cam.sensor.full_well_e, 0.85, 0.03);
}

TEST(Light, FlickerIntegralMatchesNumericalIntegration) {
  LightConfig light;
  light.flicker = FlickerConfig{60.0, 0.35, 0.7};
  for (const double t0 : {0.0, 0.0031, 0.4567}) {
    for (const double dt : {1e-4, 2e-3, 0.013}) {
      const int steps = 100000;
      double sum = 0;
      for (int i = 0; i < steps; ++i) {
        const double t = t0 + dt * (i + 0.5) / steps;  // midpoint rule
        sum += 1.0 + 0.35 * std::cos(2 * M_PI * 120.0 * t + 0.7);
      }
      EXPECT_NEAR(light.RelativeExposure(t0, t0 + dt), sum * dt / steps, 1e-9 * dt) << t0 << " " << dt;
    }
  }
  light.flicker->depth = 0;
  EXPECT_NEAR(light.RelativeExposure(0.1, 0.103), 0.003, 1e-15);
}

struct PairStats {
  double mean_dn = 0, temporal_var_dn2 = 0, spatial_var_dn2 = 0;
};

// EMVA 1288's measurement: two frames at one exposure; the temporal variance from their
// difference, the spatial variance of their mean less the temporal part
PairStats MeasurePair(const SensorModel& sensor, double photons, double exposure_s, unsigned seed) {
  const std::vector<float> flat(kN, static_cast<float>(photons));
  const std::vector<float> na = Normals(seed), nb = Normals(seed + 1);
  std::vector<std::uint16_t> a(kN), b(kN);
  sensor.Digitize12(flat.data(), na.data(), exposure_s, a.data());
  sensor.Digitize12(flat.data(), nb.data(), exposure_s, b.data());
  double sum = 0, diff2 = 0;
  for (size_t p = 0; p < kN; ++p) {
    sum += a[p] + b[p];
    const double d = static_cast<double>(a[p]) - b[p];
    diff2 += d * d;
  }
  PairStats s;
  s.mean_dn = sum / (2.0 * kN);
  s.temporal_var_dn2 = diff2 / (2.0 * kN);
  double spatial = 0;
  for (size_t p = 0; p < kN; ++p) {
    const double m = 0.5 * (a[p] + b[p]) - s.mean_dn;
    spatial += m * m;
  }
  s.spatial_var_dn2 = spatial / kN - s.temporal_var_dn2 / 2.0;
  return s;
}

TEST(Emva1288, PhotonTransferMeanAndTemporalVariance) {
  const Emva1288Config c;
  const SensorModel sensor(c, kW, kH);
  const double t = 0.003, dark_e = c.dark_current_e_s * t, K = c.gain_dn_per_e;
  for (const double photons : {0.0, 2000.0, 10000.0, 30000.0, 60000.0}) {
    const PairStats s = MeasurePair(sensor, photons, t, 11);
    const double signal_e = c.quantum_efficiency * photons;
    // EMVA 1288 (2.5) and (2.8): μ_y = K (μ_e + μ_d) + black; σ_y² = K² (σ_d² + μ_e + μ_d) + 1/12
    EXPECT_NEAR(s.mean_dn, K * (signal_e + dark_e) + c.black_level_dn, 0.2) << photons;
    const double var = K * K * (c.dark_noise_e * c.dark_noise_e + signal_e + dark_e) + 1.0 / 12.0;
    EXPECT_NEAR(s.temporal_var_dn2, var, 0.02 * var) << photons;
  }
}

// The photon transfer method of EMVA 1288 on flat-field pairs at 24 levels from dark to
// beyond saturation: K is the slope of σ²_y − σ²_y.dark against μ_y − μ_y.dark (up to
// 70 % of saturation), σ_d from the dark variance, the saturation capacity from the
// level of largest temporal variance
TEST(Emva1288, PhotonTransferRecoversGainDarkNoiseAndSaturation) {
  for (const double K : {Emva1288Config{}.gain_dn_per_e, 0.15}) {
    Emva1288Config c;
    c.gain_dn_per_e = K;
    const SensorModel sensor(c, kW, kH);
    const double t = 0.003;
    // the largest signal: the full well, or the ADC's top where it comes first
    const double saturation_e = std::min(c.full_well_e, (4095.0 - c.black_level_dn) / K);
    std::vector<double> mu, var;
    for (int level = 0; level < 24; ++level) {
      const double photons = 1.25 * saturation_e / c.quantum_efficiency * level / 23.0;
      const PairStats st = MeasurePair(sensor, photons, t, 100 + 2 * static_cast<unsigned>(level));
      mu.push_back(st.mean_dn);
      var.push_back(st.temporal_var_dn2);
    }
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    const size_t peak = static_cast<size_t>(std::max_element(var.begin(), var.end()) - var.begin());
    for (size_t i = 1; i < mu.size(); ++i) {
      const double x = mu[i] - mu[0], y = var[i] - var[0];
      if (x > 0.7 * (mu[peak] - mu[0])) continue;
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
    }
    ASSERT_GE(n, 10);
    const double K_fit = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    EXPECT_NEAR(K_fit / K, 1.0, 0.03) << "K = " << K;
    // σ_y.dark² = K² σ_d² + 1/12 (the dark current's 0.9 e⁻ of shot noise is 0.06 % of σ_d²)
    const double sigma_d = std::sqrt(var[0] - 1.0 / 12.0) / K_fit;
    EXPECT_NEAR(sigma_d / c.dark_noise_e, 1.0, 0.05) << "K = " << K;
    const double mu_e_sat = (mu[peak] - mu[0]) / K_fit;
    EXPECT_NEAR(mu_e_sat / saturation_e, 1.0, 0.05) << "K = " << K;
    std::cout << "photon transfer, K = " << K << ": K fit " << K_fit << ", σ_d " << sigma_d << " e⁻, saturation "
              << mu_e_sat << " e⁻ (expected " << saturation_e << ")\n";
  }
}

TEST(Emva1288, NonUniformitiesAreTheConfiguredOnesAndFixedPerCamera) {
  const Emva1288Config c;
  const SensorModel sensor(c, kW, kH);
  const double K = c.gain_dn_per_e;
  // dark: DSNU alone; bright: PRNU on top of it (EMVA 1288 (2.11), (2.12))
  const PairStats dark = MeasurePair(sensor, 0.0, 0.003, 21);
  EXPECT_NEAR(std::sqrt(dark.spatial_var_dn2) / K, c.dsnu_e, 0.1 * c.dsnu_e);
  const double photons = 60000.0, signal_e = c.quantum_efficiency * photons;
  const PairStats bright = MeasurePair(sensor, photons, 0.003, 23);
  const double prnu = std::sqrt(bright.spatial_var_dn2 - dark.spatial_var_dn2) / K / signal_e;
  EXPECT_NEAR(prnu, c.prnu, 0.1 * c.prnu);
  // the same camera (pattern seed) twice gives the same frame; another camera does not
  const std::vector<float> flat(kN, 20000.0f), n = Normals(5);
  std::vector<std::uint16_t> a(kN), b(kN), other(kN);
  sensor.Digitize12(flat.data(), n.data(), 0.003, a.data());
  SensorModel(c, kW, kH).Digitize12(flat.data(), n.data(), 0.003, b.data());
  Emva1288Config c2 = c;
  c2.pattern_seed = 2;
  SensorModel(c2, kW, kH).Digitize12(flat.data(), n.data(), 0.003, other.data());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
}

TEST(Emva1288, SaturationAndTheMono8Cut) {
  const Emva1288Config c;
  const SensorModel sensor(c, kW, kH);
  const std::vector<float> over(kN, static_cast<float>(3.0 * c.full_well_e / c.quantum_efficiency)), n = Normals(3);
  std::vector<std::uint16_t> y12(kN);
  std::vector<std::uint8_t> y8(kN);
  sensor.Digitize12(over.data(), n.data(), 0.003, y12.data());
  sensor.Digitize(over.data(), n.data(), 0.003, y8.data());
  EXPECT_EQ(*std::min_element(y12.begin(), y12.end()), 4095);  // the full well fills the ADC
  EXPECT_EQ(*std::min_element(y8.begin(), y8.end()), 255);
  // an ideal sensor: Mono8 is the 12-bit value's upper 8 bits
  Emva1288Config ideal = c;
  ideal.noise = false;
  const SensorModel clean(ideal, kW, kH);
  const std::vector<float> level(kN, 5000.0f);
  clean.Digitize12(level.data(), n.data(), 0.003, y12.data());
  clean.Digitize(level.data(), n.data(), 0.003, y8.data());
  const double expected12 = std::floor(c.gain_dn_per_e * (0.3 * 5000.0 + c.dark_current_e_s * 0.003) + 32.0 + 0.5);
  EXPECT_EQ(y12[1234], expected12);
  EXPECT_EQ(y8[1234], static_cast<int>(expected12) / 16);
}

TEST(Emva1288, KeptTermsGiveTheFullConversionsBits) {
  // photons over the whole range (dark to beyond the full well); a frame whose pixels
  // outside a rectangle are the kept ones converts as the full conversion does
  std::mt19937 gen(11);
  std::uniform_real_distribution<float> level(0.0f, 1.3e5f);
  std::vector<float> photons(kN);
  for (float& p : photons) p = level(gen);
  const std::vector<float> z = Normals(12);
  for (const bool noise : {true, false}) {
    Emva1288Config c;
    c.noise = noise;
    const SensorModel sensor(c, kW, kH);
    std::vector<float> mean_e, sigma_e;
    sensor.Keep(photons.data(), 0.003, &mean_e, &sigma_e);
    std::vector<std::uint8_t> full(kN), kept(kN);
    sensor.Digitize(photons.data(), z.data(), 0.003, full.data());
    for (const SensorModel::PixelRect& r : std::vector<SensorModel::PixelRect>{
             {0, 0, 0, 0}, {0, 0, kW, kH}, {100, 50, 300, 400}, {0, 10, 1, 11}, {kW - 7, kH - 3, kW, kH}}) {
      std::fill(kept.begin(), kept.end(), 0);
      sensor.DigitizeKept(photons.data(), mean_e, sigma_e, r, z.data(), 0.003, kept.data());
      EXPECT_TRUE(std::equal(full.begin(), full.end(), kept.begin()))
          << "noise " << noise << ", rect " << r.x0 << " " << r.y0 << " " << r.x1 << " " << r.y1;
      // in row ranges (what two threads do), each writing its rows alone
      for (const int split : {0, 1, 60, 225, kH}) {
        std::fill(kept.begin(), kept.end(), 0);
        sensor.DigitizeKept(photons.data(), mean_e, sigma_e, r, z.data(), 0.003, kept.data(),
                            SensorModel::PixelRect{0, 0, kW, split});
        EXPECT_TRUE(std::all_of(kept.begin() + split * kW, kept.end(), [](std::uint8_t v) { return v == 0; }));
        sensor.DigitizeKept(photons.data(), mean_e, sigma_e, r, z.data(), 0.003, kept.data(),
                            SensorModel::PixelRect{0, split, kW, kH});
        EXPECT_TRUE(std::equal(full.begin(), full.end(), kept.begin())) << "split at row " << split;
      }
      // in parts of any shape, in any order (what a consumer that converts only what it
      // reads does): each part's pixels alone, the others untouched
      std::mt19937 parts(static_cast<unsigned>(r.x0 + 7 * r.y0));
      std::fill(kept.begin(), kept.end(), 0);
      std::vector<bool> done(kN, false);
      for (int i = 0; i < 40; ++i) {
        const int x0 = std::uniform_int_distribution<int>(0, kW - 1)(parts),
                  y0 = std::uniform_int_distribution<int>(0, kH - 1)(parts);
        const int x1 = std::uniform_int_distribution<int>(x0, kW)(parts),
                  y1 = std::uniform_int_distribution<int>(y0, std::min(kH, y0 + 40))(parts);
        sensor.DigitizeKept(photons.data(), mean_e, sigma_e, r, z.data(), 0.003, kept.data(),
                            SensorModel::PixelRect{x0, y0, x1, y1});
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) done[static_cast<size_t>(y) * kW + x] = true;
      }
      size_t wrong = 0, parted = 0;
      for (size_t i = 0; i < kN; ++i) {
        parted += done[i];
        wrong += kept[i] != (done[i] ? full[i] : 0);
      }
      EXPECT_GT(parted, kN / 20);
      EXPECT_EQ(wrong, 0u) << "noise " << noise << ", rect " << r.x0 << " " << r.y0;
    }
    // inside the rectangle the photons count, outside the kept terms
    std::vector<float> brighter = photons;
    for (float& p : brighter) p *= 0.5f;
    const SensorModel::PixelRect inside{100, 50, 300, 400};
    sensor.DigitizeKept(brighter.data(), mean_e, sigma_e, inside, z.data(), 0.003, kept.data());
    std::vector<std::uint8_t> halved(kN);
    sensor.Digitize(brighter.data(), z.data(), 0.003, halved.data());
    const size_t in = 200 * kW + 200, out = 10 * kW + 10;
    EXPECT_EQ(kept[in], halved[in]);
    EXPECT_EQ(kept[out], full[out]);
    EXPECT_NE(full[out], halved[out]);
  }
  const SensorModel sensor(Emva1288Config{}, kW, kH);
  std::vector<std::uint8_t> out(kN);
  EXPECT_THROW(sensor.DigitizeKept(photons.data(), {}, {}, {}, z.data(), 0.003, out.data()), std::invalid_argument);
  std::vector<float> mean_e, sigma_e;
  sensor.Keep(photons.data(), 0.003, &mean_e, &sigma_e);
  EXPECT_THROW(sensor.DigitizeKept(photons.data(), mean_e, sigma_e, {}, z.data(), 0.003, out.data(),
                                   SensorModel::PixelRect{0, 5, kW, 4}),
               std::invalid_argument);
  EXPECT_THROW(sensor.DigitizeKept(photons.data(), mean_e, sigma_e, {}, z.data(), 0.003, out.data(),
                                   SensorModel::PixelRect{0, 0, kW, kH + 1}),
               std::invalid_argument);
  EXPECT_THROW(sensor.DigitizeKept(photons.data(), mean_e, sigma_e, {}, z.data(), 0.003, out.data(),
                                   SensorModel::PixelRect{-1, 0, 10, 10}),
               std::invalid_argument);
}

TEST(CameraSensor, FlickerMovesFrameBrightnessAsTheExposureIntegral) {
  CameraConfig cam;
  cam.subframes = 1;  // one render at mid-exposure, no jitter
  cam.exposure_s = 0.002;
  cam.distortion.assign(5, 0.0);  // the render's own pixels, unscaled
  cam.vignetting = false;
  LightConfig light;
  light.irradiance_w_m2 = 5.0;
  light.flicker = FlickerConfig{50.0, 0.3, 0.4};
  CameraSensor sensor(cam, light, rig::Bodies{}, Normals(7, 1u << 19));
  Renderer renderer(cam, rig::Bodies{});
  const cv::Rect patch(500, 20, 100, 60);  // the wall
  const std::vector<float>& img = renderer.Render(rig::Pose{});
  double radiance = 0;
  for (int r = patch.y; r < patch.y + patch.height; ++r)
    for (int u = patch.x; u < patch.x + patch.width; ++u) radiance += img[static_cast<size_t>(r) * kW + u];
  radiance /= patch.area();
  const Emva1288Config& c = cam.sensor;
  const double K = c.gain_dn_per_e, rate = cam.PhotonRatePerPx(light);
  std::vector<double> measured, predicted;
  std::mt19937 gen(1);
  for (int k = 0; k < 60; ++k) {
    const double trigger = 0.0137 * k;  // not locked to the 10 ms flicker period
    const cv::Mat f = sensor.Expose({rig::Pose{}}, trigger, static_cast<std::uint32_t>(gen()));
    measured.push_back(cv::mean(f(patch))[0]);
    const double e =
        c.quantum_efficiency * rate * radiance * light.RelativeExposure(trigger, trigger + cam.exposure_s) +
        c.dark_current_e_s * cam.exposure_s;
    // Mono8 keeps ⌊y12 / 16⌋ of an integer y12 spread over many DN: 7.5 / 16 below y12 / 16
    predicted.push_back((K * e + c.black_level_dn) / 16.0 - 7.5 / 16.0);
  }
  auto variance = [](const std::vector<double>& x) {
    const double m = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
    double v = 0;
    for (double xi : x) v += (xi - m) * (xi - m);
    return v / x.size();
  };
  for (size_t k = 0; k < measured.size(); ++k) EXPECT_NEAR(measured[k], predicted[k], 0.15) << k;
  EXPECT_GT(variance(predicted), 25.0);  // the flicker is visible: several DN frame to frame
  EXPECT_NEAR(variance(measured), variance(predicted), 0.03 * variance(predicted));
}

}  // namespace
}  // namespace twin::vision

namespace twin::vision {
namespace {

// the spread of a vertical edge's derivative across a row band; variances add under
// convolution, so a blur's σ² is what it adds to the sharp edge's
double EdgeSigmaPx(const cv::Mat& frame, int col0, int col1, int row0, int row1) {
  std::vector<double> profile(static_cast<size_t>(col1 - col0), 0.0);
  for (int r = row0; r < row1; ++r)
    for (int c = col0; c < col1; ++c) profile[static_cast<size_t>(c - col0)] += frame.at<std::uint8_t>(r, c);
  double w = 0, m = 0, m2 = 0;
  for (size_t i = 1; i < profile.size(); ++i) {
    const double d = std::abs(profile[i] - profile[i - 1]), x = i - 0.5;
    w += d, m += d * x, m2 += d * x * x;
  }
  m /= w;
  return std::sqrt(m2 / w - m * m);
}

TEST(Optics, DefocusBlursAsTheThinLensPredicts) {
  CameraConfig cam;
  cam.distortion.assign(5, 0.0);
  cam.vignetting = false;
  cam.sensor.noise = false;
  cam.f_number = 1.4;
  LightConfig light;
  light.irradiance_w_m2 = 1.5;  // f/1.4 gathers 4× the light of f/2.8
  const CheckerboardTarget board{3, 3, 0.1};
  const cv::Matx33d R = cv::Matx33d::eye();
  const cv::Vec3d t(-0.1, -0.1, 1.45);  // the board at the rail plane's distance
  std::vector<double> variance;
  for (const double focus : {1.45, 0.6, 0.45}) {
    cam.focus_distance_m = focus;
    CameraSensor sensor(cam, light, rig::Bodies{}, Normals(1, 1u << 19));
    const cv::Mat f = sensor.ExposeBoard(board, R, t, 0.0, 0);
    // a vertical edge of the board, at x = 0.1 in its frame, in the middle of a square row
    const int col = static_cast<int>(std::lround(cam.fx_px() * (t[0] + 0.1) / t[2] + cam.cx_px()));
    const int row = static_cast<int>(std::lround(cam.fx_px() * (t[1] + 0.05) / t[2] + cam.cy_px()));
    const double s = EdgeSigmaPx(f, col - 8, col + 8, row - 5, row + 5);
    variance.push_back(s * s);
    if (focus == 1.45) {
      EXPECT_LT(cam.BlurSigmaPx(light), CameraSensor::kMinBlurSigmaPx);  // in focus: diffraction alone, about 0.1 px
      continue;
    }
    const double measured = std::sqrt(variance.back() - variance.front()), predicted = cam.BlurSigmaPx(light);
    std::cout << "focus " << focus << " m: the edge's added blur σ " << measured << " px, the thin lens's " << predicted
              << " px\n";
    EXPECT_NEAR(measured, predicted, 0.06);
  }
  EXPECT_GT(std::sqrt(variance.back() - variance.front()), 0.7);  // far out of focus: a clear blur
}

}  // namespace
}  // namespace twin::vision
