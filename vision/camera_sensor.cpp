#include "vision/camera_sensor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace twin::vision {
namespace {
// a rotated-grid pattern of sub-pixel offsets
constexpr double kJitter[8][2] = {{0.125, 0.375}, {-0.375, 0.125}, {-0.125, -0.375}, {0.375, -0.125},
                                  {0.0, 0.0},     {-0.25, 0.25},   {0.25, 0.25},     {-0.25, -0.25}};
}  // namespace

CameraSensor::CameraSensor(const CameraConfig& camera, const LightConfig& light, const BenchGeometry& geometry,
                           std::vector<float> normal_table)
    : camera_(camera),
      light_(light),
      renderer_(camera, geometry),
      sensor_(camera.sensor, CameraConfig::kWidthPx, CameraConfig::kHeightPx),
      table_(std::move(normal_table)) {
  if (table_.size() < static_cast<size_t>(CameraConfig::kWidthPx) * CameraConfig::kHeightPx) {
    throw std::invalid_argument("the noise table must hold at least one frame of draws");
  }
  photons_.resize(static_cast<size_t>(CameraConfig::kWidthPx) * CameraConfig::kHeightPx);
}

std::vector<double> CameraSensor::SubframeOffsets() const {
  const int n = camera_.motion_blur ? std::max(1, camera_.subframes) : 1;
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(camera_.exposure_s * (i + 0.5) / n);
  return t;
}

cv::Mat CameraSensor::Expose(const std::vector<BenchPose>& poses, double trigger_s, std::uint32_t noise_offset) {
  std::fill(photons_.begin(), photons_.end(), 0.0f);
  const double rate = camera_.PhotonRatePerPx(light_);
  const double slice_s = camera_.exposure_s / static_cast<double>(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const double* j = poses.size() > 1 ? kJitter[i % 8] : kJitter[4];
    const std::vector<float>& img = renderer_.Render(poses[i], j[0], j[1]);
    // photons per unit radiance factor in this sub-frame's part of the exposure
    const double t0 = trigger_s + slice_s * static_cast<double>(i);
    const float weight = static_cast<float>(rate * light_.RelativeExposure(t0, t0 + slice_s));
    for (size_t p = 0; p < photons_.size(); ++p) photons_[p] += weight * img[p];
  }
  cv::Mat frame(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1);
  // each frame reads the table contiguously from its own offset
  const size_t start = noise_offset % (table_.size() - photons_.size() + 1);
  sensor_.Digitize(photons_.data(), table_.data() + start, camera_.exposure_s, frame.ptr<std::uint8_t>());
  return frame;
}

}  // namespace twin::vision
