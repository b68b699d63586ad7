#include "vision/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "engine/core/random.h"

namespace twin::vision {

double LightConfig::RelativeExposure(double t0_s, double t1_s) const {
  const double steady = t1_s - t0_s;
  if (!flicker || flicker->depth == 0.0) return steady;
  const double w = 4.0 * M_PI * flicker->mains_hz;
  return steady +
         flicker->depth / w * (std::sin(w * t1_s + flicker->phase_rad) - std::sin(w * t0_s + flicker->phase_rad));
}

SensorModel::SensorModel(const Emva1288Config& config, int width_px, int height_px)
    : config_(config), pixels_(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px)) {
  gain_.assign(pixels_, static_cast<float>(config.quantum_efficiency));
  offset_.assign(pixels_, 0.0f);
  if (!config.noise) return;
  core::Rng rng(config.pattern_seed, "camera/fixed_pattern");
  for (std::size_t p = 0; p < pixels_; ++p) {
    gain_[p] = static_cast<float>(config.quantum_efficiency * std::max(0.0, 1.0 + config.prnu * rng.Normal()));
    offset_[p] = static_cast<float>(config.dsnu_e * rng.Normal());
  }
}

template <class Out, class Store>
void SensorModel::Convert(const float* photons, const float* normals, double exposure_s, Out* out, Store store) const {
  const float dark_e = static_cast<float>(config_.dark_current_e_s * exposure_s);
  const float dark2 = static_cast<float>(config_.dark_noise_e * config_.dark_noise_e);
  const float full_well = static_cast<float>(config_.full_well_e);
  const float k = static_cast<float>(config_.gain_dn_per_e);
  const float black = static_cast<float>(config_.black_level_dn);
  const bool noise = config_.noise;
  // restrict: the 8-bit output could otherwise alias the inputs, which keeps the
  // compiler from vectorizing the loop
  const float* __restrict ph = photons;
  const float* __restrict z = normals;
  const float* __restrict gain = gain_.data();
  const float* __restrict offset = offset_.data();
  Out* __restrict o = out;
  // one loop with noise and one without, each without a branch inside
  const std::size_t n = pixels_;
  auto run = [&](auto with_noise) {
    for (std::size_t p = 0; p < n; ++p) {
      const float signal = ph[p] * gain[p];
      float e = signal + dark_e + offset[p];
      if constexpr (decltype(with_noise)::value) e += std::sqrt(signal + dark_e + dark2) * z[p];
      // the charge saturates at the full well; the dark noise below zero is the analog
      // signal's, which the black level keeps inside the ADC's range
      e = std::min(e, full_well);
      // rounded to the nearest code and clipped to the ADC's range: truncating the
      // clipped value is the floor of the unclipped one there (and vectorizes)
      const int y12 = static_cast<int>(std::max(0.0f, std::min(k * e + black + 0.5f, 4095.0f)));
      o[p] = store(y12);
    }
  };
  if (noise) {
    run(std::true_type{});
  } else {
    run(std::false_type{});
  }
}

void SensorModel::Digitize(const float* photons, const float* normals, double exposure_s, std::uint8_t* mono8) const {
  Convert(photons, normals, exposure_s, mono8, [](int y12) { return static_cast<std::uint8_t>(y12 >> 4); });
}

void SensorModel::Digitize12(const float* photons, const float* normals, double exposure_s, std::uint16_t* y12) const {
  Convert(photons, normals, exposure_s, y12, [](int y) { return static_cast<std::uint16_t>(y); });
}

}  // namespace twin::vision
