#include "engine/loop/vision_pipeline.h"

#include <algorithm>

namespace twin::engine {
namespace {

// The noise table of `seed`'s "camera/noise" stream, and `rng` (that stream) past it.
// The last one made on this thread is kept with the stream's state after it: a bench
// worker takes the jobs of one seed one after another (RunBench), and each run would
// draw the same 2^19 normals again (Box–Muller). Cost, not result.
struct Drawn {
  std::uint64_t seed = 0;
  vision::NormalDraws table;
  core::Rng after{0};
};

Drawn& LastDrawn() {
  thread_local Drawn last;
  return last;
}

vision::NormalDraws TableOf(std::uint64_t seed, core::Rng* rng) {
  Drawn& last = LastDrawn();
  if (!last.table || last.seed != seed) {
    last.table = vision::NormalTable(*rng);
    last.seed = seed;
    last.after = *rng;
  } else {
    *rng = last.after;
  }
  return last.table;
}

}  // namespace

VisionPipeline::VisionPipeline(const LoopConfig& config, std::uint64_t seed, int render_threads, bool whole_frames)
    : rng_(seed, "camera/noise"),
      sensor_(config.camera, config.light, config.vision.geometry, TableOf(seed, &rng_), render_threads),
      estimator_(config.vision.EstimatorCalibration(config.camera), config.vision.geometry, config.vision.estimator),
      whole_frames_(whole_frames) {
  // first calls pay for llvmpipe's shader compilation and OpenCV's set-up: make them
  // here, on a throwaway estimator, so the first measured compute time is a real one;
  // a rig from the pool has been drawn with, and its thread has estimated, before
  if (sensor_.reused_rig()) return;
  vision::Estimator warm_up(config.vision.EstimatorCalibration(config.camera), config.vision.geometry,
                            config.vision.estimator);
  const std::vector<rig::Pose> upright(sensor_.SubframeOffsets().size());
  for (int i = 0; i < 3; ++i) warm_up.Estimate(sensor_.Expose(upright, 0.0, 0));
}

CapturedFrame VisionPipeline::Capture(const std::vector<rig::Pose>& poses, double t_s) {
  CapturedFrame f = Form(poses, t_s);
  Estimate(f, t_s);
  return f;
}

CapturedFrame VisionPipeline::Form(const std::vector<rig::Pose>& poses, double t_s) {
  CapturedFrame f;
  const std::uint32_t noise_offset = static_cast<std::uint32_t>(rng_.Next());
  f.image = whole_frames_ ? sensor_.Expose(poses, t_s, noise_offset) : sensor_.ExposeDeferred(poses, t_s, noise_offset);
  if (keep_y12_) f.y12 = sensor_.LastFrame12();
  return f;
}

void VisionPipeline::BeginForm(const std::vector<rig::Pose>& poses, double t_s) {
  if (whole_frames_) {
    formed_ = Form(poses, t_s);
    return;
  }
  sensor_.BeginExposeDeferred(poses, t_s, static_cast<std::uint32_t>(rng_.Next()));
}

CapturedFrame VisionPipeline::FinishForm() {
  CapturedFrame f;
  if (formed_) {
    f = std::move(*formed_);
    formed_.reset();
  } else {
    f.image = sensor_.FinishExposure();
  }
  return f;
}

void VisionPipeline::Estimate(CapturedFrame& f, double t_s) {
  double converting_s = 0;
  const vision::Estimator::PixelDemand convert = [&](const cv::Rect& r) { converting_s += sensor_.Convert(r); };
  const auto start = std::chrono::steady_clock::now();
  f.detection = external_ ? external_(f.image, t_s)
                          : estimator_.Estimate(f.image, whole_frames_ ? vision::Estimator::PixelDemand{} : convert);
  if (f.detection) f.state = velocity_.Update(t_s, f.detection->alpha_m, f.detection->theta_rad);
  f.compute_s =
      std::max(0.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - converting_s);
}

}  // namespace twin::engine
