// The camera in the loop, for the engine: the virtual camera (renders over the
// exposure, sensor noise from the "camera/noise" stream) and the OpenCV estimator,
// with velocities by difference. The estimator's wall time is measured with a steady
// clock around the real pipeline; the closed loop decides whether that measured time,
// a model or a replayed trace becomes part of τsc.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "engine/core/random.h"
#include "engine/loop/loop_config.h"
#include "vision/camera/camera_sensor.h"
#include "vision/estimate/estimator.h"

namespace twin::engine {

struct CapturedFrame {
  cv::Mat image;                               // mono8, 659×494 (see VisionPipeline's whole_frames)
  cv::Mat y12;                                 // the sensor's 12-bit codes, where kept (KeepY12)
  std::optional<vision::Detection> detection;  // empty: nothing usable in the frame
  std::optional<vision::StateEstimate> state;  // with velocities by difference
  double compute_s = 0.0;                      // measured estimator time
};

class VisionPipeline {
 public:
  // render_threads: vision::CameraSensor's. Without whole_frames the image holds only
  // the pixels the estimator read (the sensor converts nothing else; the others are 0),
  // and the estimator's measured time leaves out their conversion, which a camera does
  // before it sends a frame
  VisionPipeline(const LoopConfig& config, std::uint64_t seed, int render_threads = 1, bool whole_frames = true);
  std::vector<double> SubframeOffsets() const { return sensor_.SubframeOffsets(); }
  double camera_latency_s() const { return sensor_.config().latency_s(); }
  const vision::ExposureTiming& timing() const { return sensor_.timing(); }
  // `poses` at SubframeOffsets() after the trigger s_k = t_s: Form, then Estimate
  CapturedFrame Capture(const std::vector<rig::Pose>& poses, double t_s);
  // the frame of `poses` without its estimate (detection and state empty)
  CapturedFrame Form(const std::vector<rig::Pose>& poses, double t_s);
  // Form in two halves (vision::CameraSensor::BeginExposeDeferred): the caller may go
  // on with the simulation between them while the second renderer draws; the same
  // frame. With whole frames BeginForm forms it all. FinishForm before anything else
  // of this pipeline but DrawAhead.
  void BeginForm(const std::vector<rig::Pose>& poses, double t_s);
  CapturedFrame FinishForm();
  // the estimator on the frame Form gave last (the sensor converts its pixels on demand
  // until the next Form), with the trigger t_s
  void Estimate(CapturedFrame& f, double t_s);
  // frames are estimated by `external` instead, timed the same way (with whole frames)
  void UseEstimator(vision::ExternalEstimator external) { external_ = std::move(external); }
  // each frame also keeps the sensor's 12-bit codes (CapturedFrame::y12; whole frames only)
  void KeepY12() { keep_y12_ = whole_frames_; }
  // with a second renderer, it draws the next exposure's first sub-frames (these
  // poses) while the caller goes on (vision::CameraSensor::DrawAhead)
  void DrawAhead(const std::vector<rig::Pose>& first_poses) { sensor_.DrawAhead(first_poses); }

 private:
  core::Rng rng_;
  vision::CameraSensor sensor_;
  vision::Estimator estimator_;
  vision::VelocityByDifference velocity_;
  bool whole_frames_;
  std::optional<CapturedFrame> formed_;  // BeginForm's, with whole frames
  vision::ExternalEstimator external_;
  bool keep_y12_ = false;
};

}  // namespace twin::engine
