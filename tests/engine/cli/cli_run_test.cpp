// `twin run` as a user runs it: its files, its statuses, its video and its renderers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <regex>

#include "engine/core/cpus.h"
#include "engine/outputs/video_codec.h"
#include "engine/outputs/video_writer.h"
#include "cli/cli_test_util.h"
#include "vision/optics/calibration.h"

namespace twin {
namespace {

TEST(CliRun, WritesSamplesAndSummaryDeterministically) {
  testing::TempDir dir;
  const std::string scene = testing::SourcePath("scenes/nipvss.yaml");
  const std::string a = (dir.path() / "a").string(), b = (dir.path() / "b").string();
  for (const std::string& out : {a, b}) {
    const auto r = testing::RunCommand(
        kTwin + " run " + scene + " --set simulation.duration_s=2 --set '" +
        "vision.compute_time={mode: model, delay: {model: uniform, min_s: 0.015, max_s: 0.016}}' --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const std::string csv = testing::ReadFile(a + "/samples.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')).substr(0, 40), "k,t_s,alpha_m,theta_rad,alpha_dot_mps,th");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 102);  // header + s_0 .. s_100
  EXPECT_EQ(csv, testing::ReadFile(b + "/samples.csv"));
  const auto summary = nlohmann::json::parse(testing::ReadFile(a + "/summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  for (const char* key :
       {"MCP_m", "SCP_m", "MPA_rad", "SPA_rad", "rms_theta_rad", "max_abs_theta_rad", "control_effort_rms"}) {
    EXPECT_TRUE(summary["metrics"].contains(key)) << key;
  }
  EXPECT_GT(summary["wall_s"].get<double>(), 0.0);
  // the camera's error against the truth at the trigger, as samples.csv has them
  std::istringstream rows(csv);
  std::string row;
  std::getline(rows, row);
  double sum2 = 0, max = 0;
  int n = 0;
  while (std::getline(rows, row)) {
    std::vector<std::string> cells;
    std::stringstream cut(row);
    for (std::string cell; std::getline(cut, cell, ',');) cells.push_back(cell);
    if (cells.size() < 25 || cells[24] != "1") continue;         // detected
    const double e = std::stod(cells[7]) - std::stod(cells[3]);  // meas_theta_rad − theta_rad
    sum2 += e * e, max = std::max(max, std::abs(e)), ++n;
  }
  const auto& error = summary["vision"]["measurement_error"];
  EXPECT_EQ(error["frames"], n);
  EXPECT_NEAR(error["theta_rad"]["rms"].get<double>(), std::sqrt(sum2 / n), 1e-8);
  EXPECT_NEAR(error["theta_rad"]["max"].get<double>(), max, 1e-8);
  EXPECT_GT(error["alpha_m"]["rms"].get<double>(), 0.0);
}

TEST(CliRun, ProfileGivesTheWallTimePerStage) {
  testing::TempDir dir;
  const auto r = testing::RunCommand(kTwin + " run " + testing::SourcePath("scenes/nipvss.yaml") +
                                     " --set simulation.duration_s=0.4 --profile --out " + dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("render"), std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(testing::ReadFile(dir.path().string() + "/summary.json"));
  const auto& p = summary["profile"];
  double total = 0;
  for (const char* stage :
       {"physics", "render", "sensor", "estimator", "control", "network", "loop", "video", "outputs"}) {
    ASSERT_TRUE(p["stages_s"].contains(stage)) << stage;
    EXPECT_GE(p["stages_s"][stage].get<double>(), 0.0) << stage;
    total += p["stages_s"][stage].get<double>();
  }
  EXPECT_NEAR(p["total_s"].get<double>(), total, 1e-12);
  EXPECT_GT(p["stages_s"]["physics"].get<double>(), 0.0);  // timed only with --profile
  EXPECT_GT(p["stages_s"]["render"].get<double>(), 0.0);   // 20 frames of 4 sub-frames were drawn
  EXPECT_GT(p["stages_s"]["estimator"].get<double>(), 0.0);
  // the stages account for the run's wall time (the rest is the set-up before the loop)
  EXPECT_LE(total - p["stages_s"]["outputs"].get<double>(), summary["wall_s"].get<double>());
  EXPECT_NEAR(p["realtime_factor"].get<double>(), 0.4 / total, 1e-9);
}

TEST(CliRun, AFallIsAStatusAndExitsZero) {
  testing::TempDir dir;
  const auto r = testing::RunCommand(kTwin + " run " + testing::SourcePath("scenes/nipvss.yaml") +
                                     " --controller lqr --set 'baseline={type: lqr, gain: [[0, 0, 0, 0]]}' --out " +
                                     dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(testing::ReadFile(dir.path().string() + "/summary.json"));
  EXPECT_EQ(summary["status"], "fell");
  EXPECT_EQ(summary["controller"], "lqr");
}

TEST(CliRun, BadSceneWritesNothing) {
  testing::TempDir dir;
  const std::string out = (dir.path() / "never").string();
  const auto r = testing::RunCommand(kTwin + " run " + testing::SourcePath("scenes/nipvss.yaml") +
                                     " --set sampling.N1=0 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--set sampling.N1"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace twin

namespace twin {
namespace {

const std::string kModelCompute =
    " --set 'vision.compute_time={mode: model, delay: {model: uniform, min_s: 0.015, max_s: 0.016}}'";

TEST(CliVideo, WritesAnH264VideoWithOneFramePerSample) {
  testing::TempDir dir;
  const std::string video = (dir.path() / "run.mp4").string();
  const auto r = testing::RunCommand(kTwin + " run " + testing::SourcePath("scenes/nipvss.yaml") + kModelCompute +
                                     " --set simulation.duration_s=1.2 --video " + video + " --video-panel --out " +
                                     (dir.path() / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  cv::VideoCapture cap(video, cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  const int fourcc = static_cast<int>(cap.get(cv::CAP_PROP_FOURCC));
  const std::string codec{static_cast<char>(fourcc & 255), static_cast<char>((fourcc >> 8) & 255),
                          static_cast<char>((fourcc >> 16) & 255), static_cast<char>((fourcc >> 24) & 255)};
  EXPECT_TRUE(codec == "avc1" || codec == "h264" || codec == "H264") << codec;
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 50.0, 1e-6);
  int frames = 0, green_in_first = 0;
  cv::Mat img;
  while (cap.read(img)) {
    if (frames == 0) {
      EXPECT_EQ(img.cols, 659 + 359);  // camera image and side panel
      EXPECT_EQ(img.rows, 494);
      for (int v = 0; v < img.rows; ++v)
        for (int u = 0; u < 659; ++u) {
          const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
          green_in_first += p[1] > 150 && p[0] < 120 && p[2] < 120;
        }
    }
    ++frames;
  }
  EXPECT_EQ(frames, 60);           // duration / Δ
  EXPECT_GT(green_in_first, 150);  // the detected rod is drawn
  EXPECT_FALSE(std::filesystem::exists((dir.path() / "run.partial.mp4")));
}

// --video-preset reaches libx264, which names its settings in the stream: ultrafast
// codes without CABAC, the default veryfast with it, and neither they nor medium (three
// B-frames of its own) code B-frames; a preset libx264 lacks is refused
TEST(CliVideo, ThePresetAskedForIsTheOneWritten) {
  testing::TempDir dir;
  auto settings = [&](const std::string& preset) {
    const std::string video = (dir.path() / (preset + ".mp4")).string();
    const auto r = testing::RunCommand(kTwin + " run " + testing::SourcePath("scenes/nipvss.yaml") + kModelCompute +
                                       " --set simulation.duration_s=0.2 --video " + video +
                                       (preset.empty() ? "" : " --video-preset " + preset) + " --out " +
                                       (dir.path() / ("out" + preset)).string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string bytes = testing::ReadFile(video);
    const size_t at = bytes.find("options: ");
    return at == std::string::npos ? std::string() : bytes.substr(at, 700);
  };
  const std::string ultrafast = settings("ultrafast"), veryfast = settings(""), medium = settings("medium");
  EXPECT_NE(ultrafast.find("cabac=0"), std::string::npos);
  EXPECT_NE(veryfast.find("cabac=1"), std::string::npos);
  for (const std::string* s : {&ultrafast, &veryfast, &medium})
    EXPECT_NE(s->find(" bframes=0 "), std::string::npos) << *s;
  EXPECT_NE(medium.find(" subme=7 "), std::string::npos) << medium;  // medium's own search
  const auto bad = testing::RunCommand(kTwin + " run " + testing::SourcePath("scenes/nipvss.yaml") +
                                       " --video v.mp4 --video-preset fastest --out " + (dir.path() / "bad").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--video-preset"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad"));
}

// libx264's thread count changes the stream, and left to itself it follows the CPUs the
// process may use: a run pinned to one CPU writes the same file as a run on all of them
TEST(CliVideo, TheSameRunWritesTheSameFileOnOneCpuAsOnAll) {
  if (core::UsableCpus() < 2) GTEST_SKIP() << "needs two usable CPUs: on one, both runs are pinned alike";
  testing::TempDir dir;
  auto video = [&](const std::string& name, const std::string& prefix) {
    const std::string file = (dir.path() / (name + ".mp4")).string();
    const auto r = testing::RunCommand(prefix + kTwin + " run " + testing::SourcePath("scenes/nipvss.yaml") +
                                       kModelCompute + " --set simulation.duration_s=1 --video " + file +
                                       " --video-panel --out " + (dir.path() / name).string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return testing::ReadFile(file);
  };
  const std::string pinned = video("pinned", "taskset -c 0 "), all = video("all", "");
  ASSERT_FALSE(pinned.empty());
  EXPECT_TRUE(pinned == all) << "the files differ: " << pinned.size() << " and " << all.size() << " bytes";
}

// the fallback format, asked for directly: MJPG in an AVI beside the given name
TEST(CliVideo, WritesMjpgWhenAskedTo) {
  testing::TempDir dir;
  const auto r =
      testing::RunCommand(kTwin + " run " + testing::SourcePath("scenes/nipvss.yaml") +
                          " --set sensing.source=ground_truth --set simulation.duration_s=0.5 --video-mjpg --video " +
                          (dir.path() / "run.mp4").string() + " --out " + (dir.path() / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(MJPG)"), std::string::npos) << r.output;
  cv::VideoCapture cap((dir.path() / "run.avi").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  const int fourcc = static_cast<int>(cap.get(cv::CAP_PROP_FOURCC));
  EXPECT_EQ(fourcc, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'));
  int frames = 0;
  cv::Mat img;
  while (cap.read(img)) ++frames;
  EXPECT_EQ(frames, 25);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "run.mp4"));
}

TEST(CliVideo, AVideoNeverChangesTheSimulation) {
  testing::TempDir dir;
  const std::string scene = testing::SourcePath("scenes/nipvss.yaml");
  for (const std::string& sensing : {std::string(kModelCompute), std::string(" --set sensing.source=ground_truth")}) {
    const std::string plain = (dir.path() / "plain").string(), filmed = (dir.path() / "filmed").string();
    ASSERT_EQ(
        testing::RunCommand(kTwin + " run " + scene + sensing + " --set simulation.duration_s=1 --force --out " + plain)
            .exit_code,
        0);
    const auto r =
        testing::RunCommand(kTwin + " run " + scene + sensing + " --set simulation.duration_s=1 --force --out " +
                            filmed + " --video " + filmed + "/v.mp4");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(std::filesystem::exists(filmed + "/v.mp4"));
    EXPECT_EQ(testing::ReadFile(plain + "/samples.csv"), testing::ReadFile(filmed + "/samples.csv")) << sensing;
  }
}

// llvmpipe's own threads would not be in a copy of the renderer: auto then takes one
// renderer, and two are refused before the run starts
TEST(CliRun, LlvmpipesOwnThreadsLeaveOneRenderer) {
  testing::TempDir dir;
  const std::string run = "LP_NUM_THREADS=2 " + kTwin + " run " + testing::SourcePath("scenes/bench_nipvss.yaml") +
                          " --set simulation.duration_s=0.2 --out ";
  const auto with_auto = testing::RunCommand(run + (dir.path() / "auto").string());
  EXPECT_EQ(with_auto.exit_code, 0) << with_auto.output;
  const auto two = testing::RunCommand(run + (dir.path() / "two").string() + " --render-threads 2");
  EXPECT_EQ(two.exit_code, 1) << two.output;
  EXPECT_NE(two.output.find("LP_NUM_THREADS is 2"), std::string::npos) << two.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "two"));
}

TEST(CliRun, RenderThreadsNeverChangeTheSimulation) {
  testing::TempDir dir;
  const std::string scene = testing::SourcePath("scenes/bench_nipvss.yaml");
  std::vector<std::string> samples;
  // auto: two here unless pinned to one CPU
  for (const std::string threads : {"1", "2", "auto", "auto"}) {
    const std::string out = (dir.path() / std::to_string(samples.size())).string();
    const std::string pin = samples.size() == 3 ? "taskset -c 0 " : "";
    const auto r = testing::RunCommand(pin + kTwin + " run " + scene + " --set simulation.duration_s=1 --out " + out +
                                       " --render-threads " + threads);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    samples.push_back(testing::ReadFile(out + "/samples.csv"));
  }
  EXPECT_FALSE(samples[0].empty());
  for (size_t i = 1; i < samples.size(); ++i) EXPECT_EQ(samples[0], samples[i]) << i;
  const auto bad =
      testing::RunCommand(kTwin + " run " + scene + " --render-threads 3 --out " + (dir.path() / "bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad"));
}

}  // namespace
}  // namespace twin
