// The virtual Basler acA640-120gm: 659×494 px, 5.6 µm square pixels (Sony ICX618
// CCD, global shutter), mono8, GigE. A pinhole camera with a lens of focal length f
// placed at `position_m` looking at `look_at_m` (no distortion).
//
//   u = fx X_C / Z_C + cx,  v = fy (-Y_C) / Z_C + cy,  fx = fy = f / pixel_size
//
// with C the camera frame (x right, y up, z backward, OpenGL style) and image v
// pointing down. PixelToWorldPlane inverts the projection onto the rail plane z = 0:
// the calibration used to turn image positions into cart positions and angles.
//
// Timing contract: exposure starts at the trigger s_k and lasts exposure_s; the
// frame is then read out (readout_s) and sent over GigE (frame bytes / link rate)
// before processing can start: camera latency = exposure + readout + transfer.
#pragma once

#include <array>
#include <opencv2/core/matx.hpp>
#include <optional>

#include "engine/core/fields.h"

namespace twin::vision {

struct SensorNoise {
  bool enabled = true;
  double full_well_e = 10000.0;  // electrons at white (rendered intensity 1)
  double read_noise_e = 12.0;    // electrons, rms
  double dark_offset_dn = 2.0;   // black level, DN

  template <class V>
  void Fields(V& v) {
    v.Field("enabled", enabled, "shot and read noise on or off");
    v.Field("full_well_e", full_well_e, core::Positive(), "electrons at white (rendered intensity 1)");
    v.Field("read_noise_e", read_noise_e, core::NonNegative(), "read noise, electrons rms");
    v.Field("dark_offset_dn", dark_offset_dn, core::Between(0, 64), "black level, DN");
  }
};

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
  double illumination = 0.85;  // fraction of full well reached by white
  SensorNoise noise;

  template <class V>
  void Fields(V& v) {
    v.Enum("model", model_, {{0, "acA640-120gm"}}, "the camera: 659×494 mono8, 5.6 µm pixels");
    v.Field("focal_length_mm", focal_length_mm, core::Between(1, 100), "lens focal length, mm");
    v.Field("position_m", position_m, "camera position in the world frame, m");
    v.Field("look_at_m", look_at_m, "the point the optical axis goes through, m");
    v.Field("exposure_s", exposure_s, core::Between(1e-5, 0.1), "exposure from the trigger s_k, s");
    v.Field("subframes", subframes, core::Between(1, 32), "renders averaged over the exposure (motion blur)");
    v.Field("motion_blur", motion_blur, "false: one render at mid-exposure");
    v.Field("readout_s", readout_s, core::NonNegative(), "sensor readout after the exposure, s");
    v.Field("link_rate_bps", link_rate_bps, core::Positive(), "GigE link rate, bit/s");
    v.Field("illumination", illumination, core::Between(0.05, 1), "fraction of the full well reached by white");
    v.Field("noise", noise, "sensor noise");
  }
  std::optional<core::Problem> Validate() const;

  double fx_px() const { return focal_length_mm * 1e-3 / kPixelSizeM; }
  double cx_px() const { return (kWidthPx - 1) / 2.0; }
  double cy_px() const { return (kHeightPx - 1) / 2.0; }
  double transfer_s() const { return kWidthPx * kHeightPx * 8.0 / link_rate_bps; }
  double latency_s() const { return exposure_s + readout_s + transfer_s(); }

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

Pixel ProjectWorld(const CameraConfig& c, const CameraPose& pose, const cv::Vec3d& p_W);

// The point of the plane z = 0 seen at pixel (u, v); returns false when the ray is
// parallel to the plane.
bool PixelToWorldPlane(const CameraConfig& c, const CameraPose& pose, Pixel px, double* x_W, double* y_W);

}  // namespace twin::vision
