// Per-frame costs of the camera in the loop and of the closed loop's stages (Google
// Benchmark; not part of ctest), on the camera of scenes/bench_nipvss.yaml as shipped
// (every feature on) unless a benchmark's name says otherwise.
// Run: ./build/tests/twin_benchmarks --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "control/controller.h"
#include "control/design.h"
#include "engine/loop/closed_loop.h"
#include "engine/outputs/overlay.h"
#include "engine/scene/scene.h"
#include "vision/optics/calibration.h"
#include "vision/camera/camera_sensor.h"
#include "vision/estimate/estimator.h"
#include "vision/pixels/pixel_loops.h"

namespace {

using namespace twin;

const engine::Scene& Shipped() {
  static const engine::Scene scene = engine::LoadScene(TWIN_SOURCE_DIR "/scenes/bench_nipvss.yaml");
  return scene;
}

std::vector<float> Normals() {
  std::mt19937 gen(1);
  std::normal_distribution<float> n(0, 1);
  std::vector<float> t(1u << 19);
  for (float& x : t) x = n(gen);
  return t;
}

// the poses of a balancing pendulum over one exposure: each frame a little further
std::vector<rig::Pose> Poses(int subframes, int frame) {
  std::vector<rig::Pose> p;
  for (int i = 0; i < subframes; ++i) p.push_back({0.1 + 1e-4 * frame, 0.05 + 1e-4 * (frame + 0.25 * i)});
  return p;
}

// one sub-frame: the static layer is kept, the moving bodies' box is drawn
void BM_RenderSubframe(benchmark::State& state) {
  const engine::Scene& s = Shipped();
  vision::Renderer r(s.camera, s.vision.geometry, s.light);
  int k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(r.Render(Poses(1, k++)[0]).data());
}
BENCHMARK(BM_RenderSubframe)->Unit(benchmark::kMillisecond);

// the whole bench drawn (what each sub-frame cost before the static layer was kept)
void BM_RenderStaticLayer(benchmark::State& state) {
  const engine::Scene& s = Shipped();
  vision::Renderer r(s.camera, s.vision.geometry, s.light);
  double jitter = 0;
  for (auto _ : state) benchmark::DoNotOptimize(r.StaticLayer(0.0, jitter += 1e-6).data());
}
BENCHMARK(BM_RenderStaticLayer)->Unit(benchmark::kMillisecond);

// one exposure a benchmark iteration, each a little further along the swing
void ExposeFrames(benchmark::State& state, vision::CameraSensor& sensor) {
  const int n = static_cast<int>(sensor.SubframeOffsets().size());
  int k = 0;
  for (auto _ : state) {
    cv::Mat f = sensor.Expose(Poses(n, k), 0.02 * k, 1000u * static_cast<std::uint32_t>(k));
    benchmark::DoNotOptimize(f.data);
    ++k;
  }
}

// one exposure, by what is switched off: 0 nothing (as shipped), 1 sensor noise,
// 2 distortion (no remap), 3 the wall's texture, 4 motion blur (one sub-frame), 5 flicker on
void BM_ExposeFrame(benchmark::State& state) {
  engine::Scene s = Shipped();
  switch (state.range(0)) {
    case 1: s.camera.sensor.noise = false; break;
    case 2: s.camera.distortion.assign(5, 0.0); break;
    case 3: s.vision.geometry.wall.texture.reset(); break;
    case 4: s.camera.motion_blur = false; break;
    case 5: s.light.flicker = vision::FlickerConfig{50.0, 0.3, 0.0}; break;
    default: break;
  }
  vision::CameraSensor sensor(s.camera, s.light, s.vision.geometry, Normals());
  ExposeFrames(state, sensor);
}
BENCHMARK(BM_ExposeFrame)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// one exposure as shipped by 1 or 2 renderers (the second a copy in a process of its own), wall time
void BM_ExposeFrameThreads(benchmark::State& state) {
  const engine::Scene& s = Shipped();
  vision::CameraSensor sensor(s.camera, s.light, s.vision.geometry, Normals(), static_cast<int>(state.range(0)));
  ExposeFrames(state, sensor);
}
BENCHMARK(BM_ExposeFrameThreads)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_Estimator(benchmark::State& state) {
  const engine::Scene& s = Shipped();
  vision::CameraSensor sensor(s.camera, s.light, s.vision.geometry, Normals());
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 16; ++i) frames.push_back(sensor.Expose(Poses(4, 20 * i), 0.02 * i, 1000u * i));
  vision::Estimator est(s.vision.EstimatorCalibration(s.camera), s.vision.geometry, s.vision.estimator);
  const bool tracking = state.range(0) == 1;
  size_t i = 0;
  for (auto _ : state) {
    if (!tracking) est.Reset();  // full search range every frame
    benchmark::DoNotOptimize(est.Estimate(frames[i++ % frames.size()]));
  }
}
BENCHMARK(BM_Estimator)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// the pixel loops of the level state.range(0) names (0 the baseline, 1 x86-64-v3, 2
// x86-64-v4), the benchmark labelled with it; null, the benchmark skipped, where this CPU
// lacks it
const vision::pixels::Table* LevelLoops(benchmark::State& state) {
  const vision::pixels::Level level = vision::pixels::kLevels[state.range(0)];
  if (!vision::pixels::Runs(level)) {
    state.SkipWithError("this CPU does not run the level");
    return nullptr;
  }
  state.SetLabel(vision::pixels::Name(level));
  return &vision::pixels::LoopsOf(level);
}

// the sensor's conversion of a whole frame from its kept terms, with noise, by the
// pixel loops' level (0 the baseline, 1 x86-64-v3, 2 x86-64-v4; skipped where the CPU
// lacks it): what an exposure converts when every pixel is read
void BM_DigitizeKept(benchmark::State& state) {
  const vision::pixels::Table* loops = LevelLoops(state);
  if (!loops) return;
  const size_t n = static_cast<size_t>(vision::CameraConfig::kWidthPx) * vision::CameraConfig::kHeightPx;
  const std::vector<float> z = Normals(), mean(n, 12000.0f), sigma(n, 110.0f);
  std::vector<std::uint8_t> mono8(n);
  const vision::pixels::Terms t{0.9f, 1521.0f, 23000.0f, 0.178f, 32.0f};
  std::uint32_t k = 0;
  for (auto _ : state) {
    // each frame from its own offset in the table, as CameraSensor reads it
    loops->kept_to_mono8(n, mean.data(), sigma.data(), z.data() + (1000u * k++) % (z.size() - n + 1), t, mono8.data());
    benchmark::DoNotOptimize(mono8.data());
  }
}
BENCHMARK(BM_DigitizeKept)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// the undistortion of every pixel of the shipped camera (its optics, at start-up) by the
// pixel loops' level (0 the baseline, 1 x86-64-v3, 2 x86-64-v4; skipped where the CPU
// lacks it), and (3) by cv::undistortPoints, whose bits they give
void BM_UndistortFrame(benchmark::State& state) {
  const vision::Calibration c = vision::Calibration::Ideal(Shipped().camera);
  std::vector<cv::Point2d> px, out;
  for (int r = 0; r < vision::CameraConfig::kHeightPx; ++r)
    for (int col = 0; col < vision::CameraConfig::kWidthPx; ++col) px.emplace_back(col, r);
  if (state.range(0) == 3) {
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                    vision::Calibration::kUndistortIterations, vision::Calibration::kUndistortEps_px);
    for (auto _ : state) {
      cv::undistortPoints(px, out, c.K, c.D, cv::noArray(), cv::noArray(), criteria);
      benchmark::DoNotOptimize(out.data());
    }
    state.SetLabel("cv::undistortPoints");
    return;
  }
  const vision::pixels::Table* loops = LevelLoops(state);
  if (!loops) return;
  out.resize(px.size());
  for (auto _ : state) {
    loops->undistort(px.size(), &px[0].x, c.lens(), vision::Calibration::kUndistortIterations,
                     vision::Calibration::kUndistortEps_px, &out[0].x);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_UndistortFrame)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// the lens's remap and vignetting of the region a frame's moving box reaches (120 × 330
// output pixels of a barrel-distorted render) by the pixel loops' level (0 the
// baseline, 1 x86-64-v3, 2 x86-64-v4), and (3) by cv::remap and cv::multiply, whose
// bits they give
void BM_LensRemap(benchmark::State& state) {
  const int w = vision::CameraConfig::kWidthPx, h = vision::CameraConfig::kHeightPx;
  cv::Mat render(540, 700, CV_32F), map_u(h, w, CV_32F), map_v(h, w, CV_32F), cos4(h, w, CV_32F, cv::Scalar(0.9));
  cv::randu(render, 0.0, 1.0);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double x = (c - 329.5) / 1000.0, y = (r - 246.5) / 1000.0, f = 1.0 + 0.2 * (x * x + y * y);
      map_u.at<float>(r, c) = static_cast<float>(1000.0 * x * f + 350.0),
                         map_v.at<float>(r, c) = static_cast<float>(1000.0 * y * f + 270.0);
    }
  }
  cv::Mat map_xy, map_a, out(h, w, CV_32F);
  cv::convertMaps(map_u, map_v, map_xy, map_a, CV_16SC2);
  const cv::Rect roi(300, 80, 120, 330);
  if (state.range(0) == 3) {
    for (auto _ : state) {
      cv::Mat part = out(roi);
      cv::remap(render, part, map_u(roi), map_v(roi), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      cv::multiply(part, cos4(roi), part);
      benchmark::DoNotOptimize(out.data);
    }
    state.SetLabel("cv::remap, cv::multiply");
    return;
  }
  const vision::pixels::Table* loops = LevelLoops(state);
  if (!loops) return;
  for (auto _ : state) {
    for (int r = roi.y; r < roi.y + roi.height; ++r)
      loops->remap_bilinear(static_cast<size_t>(roi.width), map_xy.ptr<std::int16_t>(r) + 2 * roi.x,
                            map_a.ptr<std::uint16_t>(r) + roi.x, render.ptr<float>(), render.step1(), render.cols,
                            render.rows, cos4.ptr<float>(r) + roi.x, out.ptr<float>(r) + roi.x);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_LensRemap)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// the Hough transform's votes for one angle of 3 000 edge points (about a tracking
// frame's), about one in twenty of them into 40 stored cells, by the pixel loops' level
void BM_HoughVotes(benchmark::State& state) {
  std::mt19937 gen(3);
  std::uniform_int_distribution<int> px(0, 658);
  std::vector<float> xs(3000), ys(3000);
  for (size_t i = 0; i < xs.size(); ++i) xs[i] = static_cast<float>(px(gen)), ys[i] = static_cast<float>(px(gen) % 494);
  const float c = std::cos(0.2f), s = std::sin(0.2f);
  std::vector<int> votes(40);
  const vision::pixels::Table* loops = LevelLoops(state);
  if (!loops) return;
  for (auto _ : state) {
    loops->hough_votes(xs.size(), xs.data(), ys.data(), c, s, 300, 40, votes.data());
    benchmark::DoNotOptimize(votes.data());
  }
}
BENCHMARK(BM_HoughVotes)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// one update of the predictor (13)+(42) of the shipped scene's design
void BM_ControllerUpdate(benchmark::State& state) {
  const engine::Scene& s = Shipped();
  control::SampledController c =
      control::MakeController("predictor", control::DesignController(s.design), s.design.sampling.N1);
  c.Update(0, nullptr);
  control::Measurement m{0, control::Vector::Zero(4)};
  std::int64_t k = 1;
  for (auto _ : state) {
    m.k = k - 1;  // the measurement of the sample before
    m.x(1) = 1e-3 * static_cast<double>(k % 7);
    benchmark::DoNotOptimize(c.Update(k++, &m));
  }
}
BENCHMARK(BM_ControllerUpdate)->Unit(benchmark::kMicrosecond);

void BM_Overlay(benchmark::State& state) {
  const engine::Scene& s = Shipped();
  vision::CameraSensor sensor(s.camera, s.light, s.vision.geometry, Normals());
  const cv::Mat img = sensor.Expose(Poses(4, 0), 0.0, 0);
  vision::Estimator est(s.vision.EstimatorCalibration(s.camera), s.vision.geometry, s.vision.estimator);
  const std::optional<vision::Detection> det = est.Estimate(img);
  engine::FrameView v;
  v.image = &img;
  v.detection = &det;
  v.true_pose = {0.1, 0.05};
  v.u = Eigen::VectorXd::Zero(1);
  for (auto _ : state) benchmark::DoNotOptimize(engine::DrawOverlay(v, "bench").data);
}
BENCHMARK(BM_Overlay)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
