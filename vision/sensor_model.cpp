#include "vision/sensor_model.h"

#include <algorithm>
#include <cmath>

#include "engine/core/random.h"

namespace twin::vision {

double LightConfig::RelativeExposure(double t0_s, double t1_s) const {
  const double steady = t1_s - t0_s;
  if (!flicker || flicker->depth == 0.0) return steady;
  const double w = 4.0 * M_PI * flicker->mains_hz;
  return steady + flicker->depth / w * (std::sin(w * t1_s + flicker->phase_rad) - std::sin(w * t0_s + flicker->phase_rad));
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
  for (std::size_t p = 0; p < pixels_; ++p) {
    const float signal = photons[p] * gain_[p];
    float e = signal + dark_e + offset_[p];
    if (noise) e += std::sqrt(signal + dark_e + dark2) * normals[p];
    // the charge saturates at the full well; the dark noise below zero is the analog
    // signal's, which the black level keeps inside the ADC's range
    e = std::min(e, full_well);
    const float y12 = std::clamp(std::floor(k * e + black + 0.5f), 0.0f, 4095.0f);
    out[p] = store(y12);
  }
}

void SensorModel::Digitize(const float* photons, const float* normals, double exposure_s, std::uint8_t* mono8) const {
  Convert(photons, normals, exposure_s, mono8, [](float y12) { return static_cast<std::uint8_t>(y12 * (1.0f / 16.0f)); });
}

void SensorModel::Digitize12(const float* photons, const float* normals, double exposure_s, std::uint16_t* y12) const {
  Convert(photons, normals, exposure_s, y12, [](float y) { return static_cast<std::uint16_t>(y); });
}

}  // namespace twin::vision
