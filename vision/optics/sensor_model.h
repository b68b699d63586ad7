// The light on the bench and the camera's sensor, after the linear camera model of
// EMVA 1288 (Release 4.0, "Standard for Characterization of Image Sensors and Cameras",
// Section 2): photons → electrons → digital numbers.
//
// Light (LightConfig): the bench is lit with an irradiance E(t) in the camera's band,
//   E(t) = E0 · (1 + m cos(2π · 2 f_mains · t + φ))
// (lamps on mains flicker at twice its frequency; m the modulation depth, IEEE 1789's
// "percent flicker" over 100). A Lambertian surface of reflectance ρ then has the
// radiance L = ρ E / π, and a lens of f-number N and transmission T gives the image
// irradiance T π L / (4 N²) = T ρ E / (4 N²) (paraxial; object distance ≫ f), so a
// pixel of area A collects during [t0, t1]
//   μ_p = ρ · T A / (4 N²) · λ / (h c) · ∫ E dt                           photons
// with ∫ E dt = E0 [(t1 − t0) + m/ω (sin(ω t1 + φ) − sin(ω t0 + φ))], ω = 4π f_mains.
//
// Sensor (Emva1288Config), per pixel p, with the fixed patterns drawn once per camera
// (pattern_seed: one physical camera) and the temporal noise per frame:
//   μ_e = η μ_p (1 + PRNU_p)                 quantum efficiency η, photo-response non-uniformity
//   μ_d = I_dark t_exp + DSNU_p              dark current and dark-signal non-uniformity, e⁻
//   e   = min(μ_e + μ_d + √(μ_e + I_dark t_exp + σ_d²) · n, full well)
//                                            shot noise (Poisson, as a normal law) and dark
//                                            noise σ_d; the charge saturates at the full well
//                                            (below zero: the dark noise of the analog signal)
//   y12 = clamp(round(K e + black level), 0, 4095)     system gain K (DN/e⁻), 12-bit ADC
//   y8  = ⌊y12 / 16⌋                                   Mono8: the ADC's 8 upper bits
// so the photon transfer of EMVA 1288 (2.8) holds: σ_y² = K² σ_d² + K (μ_y − μ_y.dark) + 1/12.
//
// Defaults for the acA640-120gm's Sony ICX618 CCD are provisional (to be replaced by the
// camera's EMVA 1288 data sheet): full well 23 000 e⁻, temporal dark noise 39 e⁻, dark
// current 300 e⁻/s, η = 0.3 near 780 nm; DSNU and PRNU typical of interline CCDs.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/core/fields.h"

namespace twin::vision {

struct FlickerConfig {
  double mains_hz = 50.0;
  double depth = 0.0;  // m: (max − min) / (max + min) of the irradiance
  double phase_rad = 0.0;

  template <class V>
  void Fields(V& v) {
    v.Field("mains_hz", mains_hz, core::Between(1, 1000), "mains frequency, Hz (the light flickers at twice it)");
    v.Field("depth", depth, core::Probability(), "modulation depth m = (max − min) / (max + min)");
    v.Field("phase_rad", phase_rad, core::Between(-7, 7), "phase of the flicker at t = 0, rad");
  }
};

// One lamp, a point source, plus the room's diffuse light: a Lambertian surface of
// reflectance ρ at distance d from the lamp, its normal at angle i to the lamp, has
// the radiance factor
//   I = ρ (a + (1 − a) max(0, cos i) (d0 / d)²)
// of a surface at the bench's origin facing the lamp (d0 its distance); a is the
// ambient fraction. E0 is the irradiance such a surface receives.
struct LightConfig {
  double irradiance_w_m2 = 6.1;                     // E0 at the bench in the camera's band
  double wavelength_nm = 780.0;                     // the band's effective wavelength
  std::array<double, 3> position_m{0.4, 1.2, 1.6};  // the lamp: above the bench, beside the camera
  double ambient = 0.35;                            // the room's share of E0
  std::optional<FlickerConfig> flicker;

  template <class V>
  void Fields(V& v) {
    v.Field("irradiance_w_m2", irradiance_w_m2, core::Between(0, 1e4),
            "mean irradiance at the bench in the camera's band, W/m²");
    v.Field("wavelength_nm", wavelength_nm, core::Between(200, 1200), "effective wavelength of the band, nm");
    v.Field("position_m", position_m, "the lamp's position in the world frame, m");
    v.Field("ambient", ambient, core::Probability(), "the diffuse (room) share of the irradiance");
    v.Field("flicker", flicker, "mains flicker of the light");
  }
  // ∫ E(t) dt / E0 over [t0_s, t1_s], s
  double RelativeExposure(double t0_s, double t1_s) const;
  std::optional<core::Problem> Validate() const {
    const double d2 = position_m[0] * position_m[0] + position_m[1] * position_m[1] + position_m[2] * position_m[2];
    if (!(d2 > 0.01)) return core::Problem{"position_m", "the lamp must be at least 0.1 m from the bench's origin"};
    return std::nullopt;
  }
};

struct Emva1288Config {
  bool noise = true;  // false: no temporal noise and no fixed pattern (an ideal sensor)
  double quantum_efficiency = 0.3;
  double full_well_e = 23000.0;
  double dark_noise_e = 39.0;       // σ_d, temporal, rms
  double dark_current_e_s = 300.0;  // at the operating temperature
  double dsnu_e = 10.0;             // rms over pixels
  double prnu = 0.005;              // rms over pixels, a fraction of the signal
  double gain_dn_per_e = 0.178;     // K, 12-bit DN per electron: the full well fills the ADC
  double black_level_dn = 32.0;     // 12-bit DN (2 DN in Mono8)
  std::uint64_t pattern_seed = 1;   // the camera's own fixed pattern

  template <class V>
  void Fields(V& v) {
    v.Field("noise", noise, "false: an ideal sensor (no temporal noise, no fixed pattern)");
    v.Field("quantum_efficiency", quantum_efficiency, core::Between(0.001, 1), "η at the light's wavelength");
    v.Field("full_well_e", full_well_e, core::Between(100, 1e7), "saturation capacity, e⁻");
    v.Field("dark_noise_e", dark_noise_e, core::Between(0, 1e4), "temporal dark noise σ_d, e⁻ rms");
    v.Field("dark_current_e_s", dark_current_e_s, core::Between(0, 1e7), "dark current, e⁻/s");
    v.Field("dsnu_e", dsnu_e, core::Between(0, 1e4), "dark-signal non-uniformity, e⁻ rms over pixels");
    v.Field("prnu", prnu, core::Between(0, 0.5), "photo-response non-uniformity, a fraction rms over pixels");
    v.Field("gain_dn_per_e", gain_dn_per_e, core::Between(1e-4, 100), "system gain K, 12-bit DN per e⁻");
    v.Field("black_level_dn", black_level_dn, core::Between(0, 1024), "black level, 12-bit DN");
    v.Field("pattern_seed", pattern_seed, core::Between(0, 4611686018427387904.0),
            "seed of the camera's fixed pattern (DSNU, PRNU): one physical camera");
  }
};

// The sensor of a width × height camera with its fixed pattern.
class SensorModel {
 public:
  SensorModel(const Emva1288Config& config, int width_px, int height_px);
  // photons per pixel collected during an exposure of `exposure_s` → Mono8, row-major;
  // `normals` holds a standard normal draw per pixel (the frame's temporal noise)
  void Digitize(const float* photons, const float* normals, double exposure_s, std::uint8_t* mono8) const;
  // the same without the Mono8 cut, for characterization
  void Digitize12(const float* photons, const float* normals, double exposure_s, std::uint16_t* y12) const;
  // For photons that stay from frame to frame (the static scene), what of each pixel's
  // conversion depends on its photons alone: the mean charge η_p N + μ_dark + DSNU_p and
  // its temporal σ = √(η_p N + μ_dark + σ_d²), e⁻.
  void Keep(const float* photons, double exposure_s, std::vector<float>* mean_e, std::vector<float>* sigma_e) const;
  // pixels [x0, x1) × [y0, y1) of a frame, row 0 at the top
  struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
  };
  // Digitize, the pixels outside `changed` from what Keep made of the same photons there
  // (the same bits as Digitize, for a fraction of the work: no product with the gain, no
  // square root, 13 bytes a pixel read instead of 17); only the pixels in `part` (all
  // without one), so that parts of a frame can be done apart, each pixel alone
  void DigitizeKept(const float* photons, const std::vector<float>& mean_e, const std::vector<float>& sigma_e,
                    const PixelRect& changed, const float* normals, double exposure_s, std::uint8_t* mono8,
                    const std::optional<PixelRect>& part = std::nullopt) const;
  // the same without the Mono8 cut: the frame's 12-bit codes (all of it)
  void DigitizeKept12(const float* photons, const std::vector<float>& mean_e, const std::vector<float>& sigma_e,
                      const PixelRect& changed, const float* normals, double exposure_s, std::uint16_t* y12) const;
  const Emva1288Config& config() const { return config_; }

 private:
  template <class Out, class KeptTo, class PhotonsTo>
  void DigitizeKeptInto(const float* photons, const std::vector<float>& mean_e, const std::vector<float>& sigma_e,
                        const PixelRect& changed, const float* normals, double exposure_s, Out* out,
                        const std::optional<PixelRect>& part, KeptTo kept_to, PhotonsTo photons_to) const;
  Emva1288Config config_;
  int width_;
  std::size_t pixels_;
  std::vector<float> gain_;    // η (1 + PRNU_p)
  std::vector<float> offset_;  // DSNU_p, e⁻
};

}  // namespace twin::vision
