// The camera: renders of the bench summed over the exposure (motion blur; each
// sub-frame with its own sub-pixel jitter, which also antialiases edges), each weighted
// by the light's exposure integral over its part of the exposure (flicker), turned into
// photons per pixel and digitized by the EMVA 1288 sensor model (sensor_model.h):
//
//   μ_p = Φ · Σ_i I_i ∫_{t_i}^{t_i+1} E(t) dt / E0      Φ = CameraConfig::PhotonRatePerPx
//
// with I the rendered radiance factor (reflectance) in [0, 1]. Optics: with distortion
// the pinhole render covers a wider field (every output pixel's undistorted direction,
// plus a margin, so no black border) and one precomputed cv::remap (bilinear) moves it
// to the distorted image: output pixel (u, v) samples the render at K' Undistort(u, v);
// then cos⁴ of the chief ray's angle scales the photons (natural vignetting) and the
// lens's blur (defocus and diffraction, CameraConfig::BlurSigmaPx) is a Gaussian
// filter, applied when its σ exceeds kMinBlurSigmaPx (below it the pixel's own
// aperture, σ = 0.29 px, dominates). The
// temporal noise's
// normal draws come from a table the caller fills from its random stream (so vision
// needs no generator of its own); each frame reads it contiguously from an offset the
// caller draws.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "engine/core/random.h"
#include "vision/bench_pose.h"
#include "vision/calibration.h"
#include "vision/camera_model.h"
#include "vision/renderer.h"

namespace twin::vision {

// standard normal draws for the temporal noise from the caller's stream: a table
// longer than a frame (2^19 > 659 × 494), read from a random offset each frame
std::vector<float> NormalTable(core::Rng& rng);

// Wall time spent so far in the exposures' renders and in the rest of the image
// formation (sum of sub-frames, remap, blur, vignetting, EMVA 1288), seconds.
struct ExposureTiming {
  double render_s = 0, sensor_s = 0;
};

class CameraSensor {
 public:
  // `normal_table` must hold at least one frame of draws (659 × 494).
  CameraSensor(const CameraConfig& camera, const LightConfig& light, const BenchBodies& geometry,
               std::vector<float> normal_table);

  // sub-frame instants relative to the trigger, seconds (one at mid-exposure
  // without motion blur)
  std::vector<double> SubframeOffsets() const;

  // `poses` at SubframeOffsets() after the trigger at `trigger_s` (the light's clock);
  // returns the Mono8 frame.
  cv::Mat Expose(const std::vector<BenchPose>& poses, double trigger_s, std::uint32_t noise_offset);
  // a checkerboard target (calibration), static over the exposure, p_C = R p_B + t,
  // rendered with kBoardSamples jittered samples (antialiasing)
  static constexpr int kBoardSamples = 16;
  static constexpr double kMinBlurSigmaPx = 0.25;
  cv::Mat ExposeBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB, const cv::Vec3d& t_CB, double trigger_s,
                      std::uint32_t noise_offset);

  const CameraConfig& config() const { return camera_; }
  const ExposureTiming& timing() const { return timing_; }

 private:
  struct Optics {
    RenderView view;           // the pinhole render
    bool remap = false;        // distortion: map_u, map_v from the output pixel into the render
    cv::Mat map_u, map_v;      // CV_32F, output size
    cv::Mat cos4;              // CV_32F, output size: relative illumination
    double blur_sigma_px = 0;  // 0: no blur filter
  };
  static Optics MakeOptics(const CameraConfig& camera, const LightConfig& light);
  std::vector<float> SubframeWeights(int subframes, double trigger_s) const;
  cv::Mat Form(std::uint32_t noise_offset);

  CameraConfig camera_;
  LightConfig light_;
  Optics optics_;
  Renderer renderer_;
  SensorModel sensor_;
  std::vector<float> table_;
  cv::Mat wide_, photons_;  // CV_32F: render size, output size
  cv::Mat static_sum_;      // Σ w_i of the static layers, for static_weights_
  std::vector<float> static_weights_;
  ExposureTiming timing_;
};

}  // namespace twin::vision
