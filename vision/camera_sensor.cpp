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

CameraSensor::CameraSensor(const CameraConfig& camera, const BenchGeometry& geometry, std::vector<float> normal_table)
    : camera_(camera), renderer_(camera, geometry), table_(std::move(normal_table)) {
  if (table_.size() < static_cast<size_t>(CameraConfig::kWidthPx) * CameraConfig::kHeightPx) {
    throw std::invalid_argument("the noise table must hold at least one frame of draws");
  }
  accum_.resize(static_cast<size_t>(CameraConfig::kWidthPx) * CameraConfig::kHeightPx);
}

std::vector<double> CameraSensor::SubframeOffsets() const {
  const int n = camera_.motion_blur ? std::max(1, camera_.subframes) : 1;
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(camera_.exposure_s * (i + 0.5) / n);
  return t;
}

cv::Mat CameraSensor::Expose(const std::vector<BenchPose>& poses, std::uint32_t noise_offset) {
  std::fill(accum_.begin(), accum_.end(), 0.0f);
  for (size_t i = 0; i < poses.size(); ++i) {
    const double* j = poses.size() > 1 ? kJitter[i % 8] : kJitter[4];
    const std::vector<float>& img = renderer_.Render(poses[i], j[0], j[1]);
    for (size_t p = 0; p < accum_.size(); ++p) accum_[p] += img[p];
  }
  const float inv_n = 1.0f / static_cast<float>(poses.size());
  const SensorNoise& noise = camera_.noise;
  const float full_well = static_cast<float>(noise.full_well_e);
  const float illum = static_cast<float>(camera_.illumination);
  const float read2 = static_cast<float>(noise.read_noise_e * noise.read_noise_e);
  const float dn_per_e = 255.0f / full_well;
  const float offset = static_cast<float>(noise.dark_offset_dn);
  cv::Mat frame(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1);
  std::uint8_t* out = frame.ptr<std::uint8_t>();
  // each frame reads the table contiguously from its own offset (wrapping once), so
  // the loop vectorizes; the table is longer than a frame, so no draw repeats in it
  const size_t n = accum_.size();
  const size_t start = noise_offset % table_.size();
  auto convert = [&](size_t p0, size_t p1, const float* normals) {
    for (size_t p = p0; p < p1; ++p) {
      float e = accum_[p] * inv_n * illum * full_well;
      if (noise.enabled) e += std::sqrt(e + read2) * normals[p - p0];
      // round half up after clamping: values are ≥ 0 here
      out[p] = static_cast<std::uint8_t>(std::clamp(e * dn_per_e + offset, 0.0f, 255.0f) + 0.5f);
    }
  };
  const size_t first = std::min(n, table_.size() - start);
  convert(0, first, table_.data() + start);
  convert(first, n, table_.data());
  return frame;
}

}  // namespace twin::vision
