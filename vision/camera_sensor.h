// The camera's sensor: renders of the bench averaged over the exposure (motion blur;
// each sub-frame with its own sub-pixel jitter, which also antialiases edges), turned
// into electrons, given shot and read noise, and quantized to mono8:
//
//   e   = I · illumination · full_well                  (I the rendered intensity)
//   DN  = clamp(round((e + √(e + σ_read²) n) / full_well · 255 + offset), 0, 255)
//
// n are standard normal draws from a table the caller fills from its random stream
// (so vision needs no generator of its own); each frame reads the table contiguously
// from an offset the caller draws.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "vision/bench_pose.h"
#include "vision/camera_model.h"
#include "vision/renderer.h"

namespace twin::vision {

class CameraSensor {
 public:
  // `normal_table` must hold at least one frame of draws (659 × 494).
  CameraSensor(const CameraConfig& camera, const BenchGeometry& geometry, std::vector<float> normal_table);

  // sub-frame instants relative to the trigger, seconds (one at mid-exposure
  // without motion blur)
  std::vector<double> SubframeOffsets() const;

  // `poses` at SubframeOffsets(); returns the mono8 frame.
  cv::Mat Expose(const std::vector<BenchPose>& poses, std::uint32_t noise_offset);

  const CameraConfig& config() const { return camera_; }

 private:
  CameraConfig camera_;
  Renderer renderer_;
  std::vector<float> table_;
  std::vector<float> accum_;
};

}  // namespace twin::vision
