// Per-frame costs of the camera in the loop and of the closed loop itself (Google
// Benchmark; not part of ctest). Run: ./build/tests/twin_benchmarks --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <random>

#include "engine/loop/closed_loop.h"
#include "engine/outputs/overlay.h"
#include "vision/camera_sensor.h"
#include "vision/estimator.h"

namespace {

using namespace twin;

std::vector<float> Normals() {
  std::mt19937 gen(1);
  std::normal_distribution<float> n(0, 1);
  std::vector<float> t(1u << 19);
  for (float& x : t) x = n(gen);
  return t;
}

void BM_RenderOneView(benchmark::State& state) {
  vision::Renderer r(vision::CameraConfig{}, vision::BenchBodies{});
  double th = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(r.Render({0.1, th}).data());
    th += 1e-4;
  }
}
BENCHMARK(BM_RenderOneView)->Unit(benchmark::kMillisecond);

void BM_ExposeFrame(benchmark::State& state) {
  vision::CameraConfig cam;
  cam.subframes = static_cast<int>(state.range(0));
  vision::CameraSensor s(cam, vision::LightConfig{}, vision::BenchBodies{}, Normals());
  std::uint32_t k = 0;
  for (auto _ : state) {
    cv::Mat f =
        s.Expose(std::vector<vision::BenchPose>(static_cast<size_t>(cam.subframes), {0.1, 0.05}), 0.0, 1000 * k);
    benchmark::DoNotOptimize(f.data);
    ++k;
  }
}
BENCHMARK(BM_ExposeFrame)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

void BM_Estimator(benchmark::State& state) {
  vision::CameraConfig cam;
  vision::CameraSensor s(cam, vision::LightConfig{}, vision::BenchBodies{}, Normals());
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 16; ++i)
    frames.push_back(s.Expose(std::vector<vision::BenchPose>(4, {0.1, 0.05 + 0.002 * i}), 0.0, 1000 * i));
  vision::Estimator est(vision::Calibration::Ideal(cam), vision::BenchBodies{}, vision::EstimatorConfig{});
  const bool tracking = state.range(0) == 1;
  size_t i = 0;
  for (auto _ : state) {
    if (!tracking) est.Reset();  // full search range every frame
    benchmark::DoNotOptimize(est.Estimate(frames[i++ % frames.size()]));
  }
}
BENCHMARK(BM_Estimator)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Overlay(benchmark::State& state) {
  vision::CameraSensor s(vision::CameraConfig{}, vision::LightConfig{}, vision::BenchBodies{}, Normals());
  const cv::Mat img = s.Expose(std::vector<vision::BenchPose>(4, {0.1, 0.05}), 0.0, 0);
  vision::Estimator est(vision::Calibration::Ideal(vision::CameraConfig{}), vision::BenchBodies{},
                        vision::EstimatorConfig{});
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
