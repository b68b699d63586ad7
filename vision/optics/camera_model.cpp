#include "vision/optics/camera_model.h"

#include <cmath>
#include <stdexcept>

namespace twin::vision {
namespace {

// v / |v|, each component divided (not scaled by 1/|v|, which rounds differently)
cv::Vec3d Normalized(const cv::Vec3d& v) {
  const double n = std::sqrt(v.dot(v));
  return {v[0] / n, v[1] / n, v[2] / n};
}

}  // namespace

std::optional<core::Problem> CameraConfig::Validate() const {
  if (focus_distance_m && !(*focus_distance_m > focal_length_mm * 1e-3)) {
    return core::Problem{"focus_distance_m", "must exceed the focal length"};
  }
  if (distortion.size() != 5) {
    return core::Problem{"distortion", "expected 5 coefficients (k1, k2, p1, p2, k3), got " + std::to_string(distortion.size())};
  }
  try {
    LookAt(*this);
  } catch (const std::invalid_argument& e) {
    return core::Problem{"look_at_m", e.what()};
  }
  return std::nullopt;
}

double CameraConfig::PhotonRatePerPx(const LightConfig& light) const {
  constexpr double kPlanck_Js = 6.62607015e-34, kLight_mps = 299792458.0;  // SI 2019, exact
  const double photon_energy_J = kPlanck_Js * kLight_mps / (light.wavelength_nm * 1e-9);
  const double image_irradiance_w_m2 = lens_transmission * light.irradiance_w_m2 / (4.0 * f_number * f_number);
  return image_irradiance_w_m2 * kPixelSizeM * kPixelSizeM / photon_energy_J;
}

double CameraConfig::BlurSigmaPx(const LightConfig& light) const {
  const cv::Vec3d position(position_m.data()), look_at(look_at_m.data());
  const double d = cv::norm(look_at - position), f = focal_length_mm * 1e-3;
  const double d_f = focus_distance_m.value_or(d);
  const double c = (f / f_number) * f * std::abs(d - d_f) / (d * (d_f - f));
  const double defocus = c / 4.0, diffraction = 0.42 * light.wavelength_nm * 1e-9 * f_number;
  return std::sqrt(defocus * defocus + diffraction * diffraction) / kPixelSizeM;
}

CameraPose LookAt(const CameraConfig& c) {
  const cv::Vec3d position(c.position_m.data()), look_at(c.look_at_m.data());
  const cv::Vec3d forward = look_at - position;
  if (forward.dot(forward) < 1e-12) throw std::invalid_argument("camera look_at_m must differ from position_m");
  const cv::Vec3d back = Normalized(-forward);  // camera +z
  const cv::Vec3d right_raw = cv::Vec3d(0, 1, 0).cross(back);
  if (right_raw.dot(right_raw) < 1e-12) throw std::invalid_argument("the camera must not look straight up or down");
  const cv::Vec3d right = Normalized(right_raw);
  const cv::Vec3d up = back.cross(right);
  CameraPose p;
  for (int i = 0; i < 3; ++i) {
    p.R_WC(i, 0) = right[i];
    p.R_WC(i, 1) = up[i];
    p.R_WC(i, 2) = back[i];
  }
  p.p_WC = position;
  return p;
}

}  // namespace twin::vision
