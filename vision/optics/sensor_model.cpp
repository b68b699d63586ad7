#include "vision/optics/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "engine/core/random.h"
#include "vision/pixels/pixel_loops.h"

namespace twin::vision {

double LightConfig::RelativeExposure(double t0_s, double t1_s) const {
  const double steady = t1_s - t0_s;
  if (!flicker || flicker->depth == 0.0) return steady;
  const double w = 4.0 * M_PI * flicker->mains_hz;
  return steady +
         flicker->depth / w * (std::sin(w * t1_s + flicker->phase_rad) - std::sin(w * t0_s + flicker->phase_rad));
}

SensorModel::SensorModel(const Emva1288Config& config, int width_px, int height_px)
    : config_(config),
      width_(width_px),
      pixels_(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px)) {
  gain_.assign(pixels_, static_cast<float>(config.quantum_efficiency));
  offset_.assign(pixels_, 0.0f);
  if (!config.noise) return;
  core::Rng rng(config.pattern_seed, "camera/fixed_pattern");
  for (std::size_t p = 0; p < pixels_; ++p) {
    gain_[p] = static_cast<float>(config.quantum_efficiency * std::max(0.0, 1.0 + config.prnu * rng.Normal()));
    offset_[p] = static_cast<float>(config.dsnu_e * rng.Normal());
  }
}

namespace {

pixels::Terms MakeTerms(const Emva1288Config& c, double exposure_s) {
  return {static_cast<float>(c.dark_current_e_s * exposure_s), static_cast<float>(c.dark_noise_e * c.dark_noise_e),
          static_cast<float>(c.full_well_e), static_cast<float>(c.gain_dn_per_e), static_cast<float>(c.black_level_dn)};
}

}  // namespace

void SensorModel::Keep(const float* photons, double exposure_s, std::vector<float>* mean_e,
                       std::vector<float>* sigma_e) const {
  mean_e->resize(pixels_);
  sigma_e->resize(pixels_);
  pixels::Loops().keep(pixels_, photons, gain_.data(), offset_.data(), MakeTerms(config_, exposure_s), mean_e->data(),
                       sigma_e->data());
}

// DigitizeKept into `out` through the loops `kept_to` and `photons_to` (Mono8 or 12 bits)
template <class Out, class KeptTo, class PhotonsTo>
void SensorModel::DigitizeKeptInto(const float* photons, const std::vector<float>& mean_e,
                                   const std::vector<float>& sigma_e, const PixelRect& changed, const float* normals,
                                   double exposure_s, Out* out, const std::optional<PixelRect>& part, KeptTo kept_to,
                                   PhotonsTo photons_to) const {
  if (mean_e.size() != pixels_ || sigma_e.size() != pixels_)
    throw std::invalid_argument("SensorModel::DigitizeKept: no kept terms of this sensor's size");
  const int w = width_, h = static_cast<int>(pixels_ / static_cast<std::size_t>(width_));
  const PixelRect p = part.value_or(PixelRect{0, 0, w, h});
  if (p.x0 < 0 || p.y0 < 0 || p.x1 > w || p.y1 > h || p.x0 > p.x1 || p.y0 > p.y1)
    throw std::invalid_argument("SensorModel::DigitizeKept: a part outside the frame");
  if (p.empty()) return;
  const pixels::Terms t = MakeTerms(config_, exposure_s);
  const float* z = config_.noise ? normals : nullptr;
  auto at = [&](int row, int col) { return static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + col; };
  auto kept = [&](std::size_t from, std::size_t to) {
    if (from < to)
      kept_to(to - from, mean_e.data() + from, sigma_e.data() + from, z ? z + from : z, t, out + from);
  };
  // rows [r0, r1) of the part with no changed pixel: one run when the part is as wide as the frame
  auto kept_rows = [&](int r0, int r1) {
    if (p.x0 == 0 && p.x1 == w) {
      if (r0 < r1) kept(at(r0, 0), at(r1, 0));
      return;
    }
    for (int r = r0; r < r1; ++r) kept(at(r, p.x0), at(r, p.x1));
  };
  if (changed.empty()) {
    kept_rows(p.y0, p.y1);
    return;
  }
  // the changed columns within the part's, in each changed row of the part
  const int c0 = std::clamp(changed.x0, p.x0, p.x1), c1 = std::clamp(changed.x1, c0, p.x1);
  kept_rows(p.y0, std::min(p.y1, changed.y0));
  for (int r = std::max(p.y0, changed.y0); r < std::min(p.y1, changed.y1); ++r) {
    kept(at(r, p.x0), at(r, c0));
    if (c0 < c1) {
      const std::size_t from = at(r, c0);
      photons_to(at(r, c1) - from, photons + from, gain_.data() + from, offset_.data() + from,
                             z ? z + from : z, t, out + from);
    }
    kept(at(r, c1), at(r, p.x1));
  }
  kept_rows(std::max(p.y0, changed.y1), p.y1);
}

void SensorModel::DigitizeKept(const float* photons, const std::vector<float>& mean_e,
                               const std::vector<float>& sigma_e, const PixelRect& changed, const float* normals,
                               double exposure_s, std::uint8_t* mono8, const std::optional<PixelRect>& part) const {
  const pixels::Table& loops = pixels::Loops();
  DigitizeKeptInto(photons, mean_e, sigma_e, changed, normals, exposure_s, mono8, part, loops.kept_to_mono8,
                   loops.photons_to_mono8);
}

void SensorModel::DigitizeKept12(const float* photons, const std::vector<float>& mean_e,
                                 const std::vector<float>& sigma_e, const PixelRect& changed, const float* normals,
                                 double exposure_s, std::uint16_t* y12) const {
  const pixels::Table& loops = pixels::Loops();
  DigitizeKeptInto(photons, mean_e, sigma_e, changed, normals, exposure_s, y12, std::nullopt, loops.kept_to_y12,
                   loops.photons_to_y12);
}

void SensorModel::Digitize(const float* photons, const float* normals, double exposure_s, std::uint8_t* mono8) const {
  pixels::Loops().photons_to_mono8(pixels_, photons, gain_.data(), offset_.data(), config_.noise ? normals : nullptr,
                                   MakeTerms(config_, exposure_s), mono8);
}

void SensorModel::Digitize12(const float* photons, const float* normals, double exposure_s, std::uint16_t* y12) const {
  pixels::Loops().photons_to_y12(pixels_, photons, gain_.data(), offset_.data(), config_.noise ? normals : nullptr,
                                 MakeTerms(config_, exposure_s), y12);
}

}  // namespace twin::vision
