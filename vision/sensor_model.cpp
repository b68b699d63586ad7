#include "vision/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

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

// the conversion's constants for one exposure
struct Terms {
  float dark_e, dark2, full_well, k, black;
};

Terms MakeTerms(const Emva1288Config& c, double exposure_s) {
  return {static_cast<float>(c.dark_current_e_s * exposure_s), static_cast<float>(c.dark_noise_e * c.dark_noise_e),
          static_cast<float>(c.full_well_e), static_cast<float>(c.gain_dn_per_e), static_cast<float>(c.black_level_dn)};
}

// the charge to the 12-bit code: the charge saturates at the full well (the dark noise
// below zero is the analog signal's, which the black level keeps inside the ADC's
// range), then it is rounded to the nearest code and clipped to the ADC's range
// (truncating the clipped value is the floor of the unclipped one there, and vectorizes)
inline int Code(float e, Terms t) {
  e = std::min(e, t.full_well);
  return static_cast<int>(std::max(0.0f, std::min(t.k * e + t.black + 0.5f, 4095.0f)));
}

// pixels [from, to) from their photons; restrict: the 8-bit output could otherwise
// alias the inputs, which keeps the compiler from vectorizing the loop; one loop with
// noise and one without, each without a branch inside
template <bool kNoise, class Out, class Store>
void FromPhotons(std::size_t from, std::size_t to, const float* __restrict ph, const float* __restrict gain,
                 const float* __restrict offset, const float* __restrict z, Terms t, Out* __restrict o, Store store) {
  for (std::size_t p = from; p < to; ++p) {
    const float signal = ph[p] * gain[p];
    float e = signal + t.dark_e + offset[p];
    if constexpr (kNoise) e += std::sqrt(signal + t.dark_e + t.dark2) * z[p];
    o[p] = store(Code(e, t));
  }
}

// pixels [from, to) from their kept mean and σ (Keep): the same operations, less the
// ones on the photons alone
template <bool kNoise, class Out, class Store>
void FromKept(std::size_t from, std::size_t to, const float* __restrict mean_e, const float* __restrict sigma_e,
              const float* __restrict z, Terms t, Out* __restrict o, Store store) {
  for (std::size_t p = from; p < to; ++p) {
    float e = mean_e[p];
    if constexpr (kNoise) e += sigma_e[p] * z[p];
    o[p] = store(Code(e, t));
  }
}

}  // namespace

template <class Out, class Store>
void SensorModel::Convert(const float* photons, const float* normals, double exposure_s, Out* out, Store store) const {
  const Terms t = MakeTerms(config_, exposure_s);
  if (config_.noise) {
    FromPhotons<true>(0, pixels_, photons, gain_.data(), offset_.data(), normals, t, out, store);
  } else {
    FromPhotons<false>(0, pixels_, photons, gain_.data(), offset_.data(), normals, t, out, store);
  }
}

void SensorModel::Keep(const float* photons, double exposure_s, std::vector<float>* mean_e,
                       std::vector<float>* sigma_e) const {
  const Terms t = MakeTerms(config_, exposure_s);
  mean_e->resize(pixels_);
  sigma_e->resize(pixels_);
  const float* __restrict ph = photons;
  const float* __restrict gain = gain_.data();
  const float* __restrict offset = offset_.data();
  float* __restrict mean = mean_e->data();
  float* __restrict sigma = sigma_e->data();
  for (std::size_t p = 0; p < pixels_; ++p) {
    const float signal = ph[p] * gain[p];
    mean[p] = signal + t.dark_e + offset[p];
    sigma[p] = std::sqrt(signal + t.dark_e + t.dark2);
  }
}

void SensorModel::DigitizeKept(const float* photons, const std::vector<float>& mean_e,
                               const std::vector<float>& sigma_e, const PixelRect& changed, const float* normals,
                               double exposure_s, std::uint8_t* mono8, const std::optional<PixelRect>& part) const {
  if (mean_e.size() != pixels_ || sigma_e.size() != pixels_)
    throw std::invalid_argument("SensorModel::DigitizeKept: no kept terms of this sensor's size");
  const int w = width_, h = static_cast<int>(pixels_ / static_cast<std::size_t>(width_));
  const PixelRect p = part.value_or(PixelRect{0, 0, w, h});
  if (p.x0 < 0 || p.y0 < 0 || p.x1 > w || p.y1 > h || p.x0 > p.x1 || p.y0 > p.y1)
    throw std::invalid_argument("SensorModel::DigitizeKept: a part outside the frame");
  if (p.empty()) return;
  const Terms t = MakeTerms(config_, exposure_s);
  auto mono = [](int y12) { return static_cast<std::uint8_t>(y12 >> 4); };
  auto at = [&](int row, int col) { return static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + col; };
  auto run = [&](auto with_noise) {
    constexpr bool kNoise = decltype(with_noise)::value;
    auto kept = [&](std::size_t from, std::size_t to) {
      if (from < to) FromKept<kNoise>(from, to, mean_e.data(), sigma_e.data(), normals, t, mono8, mono);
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
      if (c0 < c1)
        FromPhotons<kNoise>(at(r, c0), at(r, c1), photons, gain_.data(), offset_.data(), normals, t, mono8, mono);
      kept(at(r, c1), at(r, p.x1));
    }
    kept_rows(std::max(p.y0, changed.y1), p.y1);
  };
  if (config_.noise) {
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
