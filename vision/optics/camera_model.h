// The virtual Basler acA640-120gm: 659×494 px, 5.6 µm square pixels (Sony ICX618
// CCD, global shutter), mono8, GigE. A pinhole camera with a lens of focal length f
// placed at `position_m` looking at `look_at_m`, with Brown–Conrady distortion
// (calibration.h) and cos⁴ vignetting:
//
//   u = fx X_C / Z_C + cx,  v = fy (-Y_C) / Z_C + cy,  fx = fy = f / pixel_size
//
// for the pinhole, with C the camera frame of LookAt (x right, y up, z backward,
// OpenGL style) and image v pointing down; Calibration::Ideal gives the same camera in
// OpenCV's conventions, with its distortion.
//
// Timing contract: exposure starts at the trigger s_k and lasts exposure_s; the
// frame is then read out (readout_s) and sent over GigE (frame bytes / link rate)
// before processing can start: camera latency = exposure + readout + transfer.
#pragma once

#include <array>
#include <opencv2/core/matx.hpp>
#include <optional>
#include <vector>

#include "engine/core/fields.h"
#include "vision/optics/sensor_model.h"

namespace twin::vision {

struct CameraConfig {
  static constexpr int kWidthPx = 659;
  static constexpr int kHeightPx = 494;
  static constexpr double kPixelSizeM = 5.6e-6;

  double focal_length_mm = 4.0;
  std::array<double, 3> position_m{0.0, 0.2, 1.45};
  std::array<double, 3> look_at_m{0.0, 0.2, 0.0};
  double exposure_s = 0.003;
  int subframes = 4;        // renders averaged over the exposure (motion blur)
  bool motion_blur = true;  // false: one render at mid-exposure
  double readout_s = 0.001;
  double link_rate_bps = 1e9;  // GigE
  // Brown–Conrady (k1, k2, p1, p2, k3), OpenCV's order, in normalized coordinates
  // (calibration.h): a moderate barrel distortion of a 4 mm lens on a 1/4-inch sensor,
  // provisional until a calibration of the bench's lens replaces it
  std::vector<double> distortion{-0.12, 0.03, 0.0, 0.0, 0.0};
  bool vignetting = true;  // the cos⁴ fall-off of image irradiance off the axis
  double f_number = 2.8;
  double lens_transmission = 0.9;
  std::optional<double> focus_distance_m;  // absent: focused on look_at_m
  Emva1288Config sensor;

  template <class V>
  void Fields(V& v) {
    v.Enum("model", model_, {{0, "acA640-120gm"}}, "the camera: 659×494 mono8, 5.6 µm pixels");
    v.Field("focal_length_mm", focal_length_mm, core::Between(1, 100), "lens focal length, mm");
    v.Field("position_m", position_m, "camera position in the world frame, m");
    v.Field("look_at_m", look_at_m, "the point the optical axis goes through, m");
    v.Field("exposure_s", exposure_s, core::Between(4e-6, 1.0), "exposure from the trigger s_k, s (the camera's 4 µs to 1 s)");
    v.Field("subframes", subframes, core::Between(1, 32), "renders averaged over the exposure (motion blur)");
    v.Field("motion_blur", motion_blur, "false: one render at mid-exposure");
    v.Field("readout_s", readout_s, core::NonNegative(), "sensor readout after the exposure, s");
    v.Field("link_rate_bps", link_rate_bps, core::Positive(), "GigE link rate, bit/s");
    v.Field("distortion", distortion, core::Between(-10, 10), "Brown–Conrady k1, k2, p1, p2, k3 (OpenCV's order)");
    v.Field("vignetting", vignetting, "the cos⁴ fall-off of image irradiance off the axis");
    v.Field("f_number", f_number, core::Between(0.7, 64), "the lens's f-number N");
    v.Field("focus_distance_m", focus_distance_m, core::Between(0.05, 1e4),
            "the distance the lens is focused at, m (default: the distance to look_at_m)");
    v.Field("lens_transmission", lens_transmission, core::Between(0.01, 1), "the lens's transmission T");
    v.Field("sensor", sensor, "the sensor, after EMVA 1288 (sensor_model.h)");
  }
  std::optional<core::Problem> Validate() const;

  double fx_px() const { return focal_length_mm * 1e-3 / kPixelSizeM; }
  double cx_px() const { return (kWidthPx - 1) / 2.0; }
  double cy_px() const { return (kHeightPx - 1) / 2.0; }
  double transfer_s() const { return kWidthPx * kHeightPx * 8.0 / link_rate_bps; }
  double latency_s() const { return exposure_s + readout_s + transfer_s(); }
  // photons a pixel collects per second from a white Lambertian surface (ρ = 1) under
  // the steady irradiance E0: T A / (4 N²) · λ / (h c) · E0 (sensor_model.h)
  double PhotonRatePerPx(const LightConfig& light) const;
  // the optics' blur at the rail plane as a Gaussian's σ, px: the thin lens's defocus
  // disk of diameter c = (f/N) f |d − d_f| / (d (d_f − f)) (σ = c/4, a uniform disk's)
  // and diffraction (the Airy core's σ ≈ 0.42 λ N), added in quadrature
  double BlurSigmaPx(const LightConfig& light) const;

 private:
  int model_ = 0;  // the one camera model there is
};

// Rigid pose of the camera: R_WC (columns: camera axes in W) and its position.
struct CameraPose {
  cv::Matx33d R_WC;
  cv::Vec3d p_WC;
};

// Throws std::invalid_argument when look_at equals the position or the view is
// parallel to the world's up axis.
CameraPose LookAt(const CameraConfig& c);

struct Pixel {
  double u = 0, v = 0;
};

}  // namespace twin::vision
