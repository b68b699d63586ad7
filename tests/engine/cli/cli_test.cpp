// The `twin` binary as a user runs it: exit codes, error messages, JSON output.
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
#include "scene_test_util.h"
#include "vision/calibration.h"

namespace twin {
namespace {

using testing::RunCommand;
using testing::SourcePath;
using testing::TempDir;

const std::string kTwin = TWIN_BINARY;

struct BadSceneCase {
  std::string from, to, expect;
};

// each case edits a shipped scene; `twin COMMAND` must exit 2 naming file:line:col and `expect`
void ExpectBadScenes(const std::string& command, const std::string& scene, const std::vector<BadSceneCase>& cases) {
  TempDir dir;
  const std::string good = testing::ReadFile(SourcePath(scene));
  for (const BadSceneCase& c : cases) {
    std::string text = good;
    ASSERT_NE(text.find(c.from), std::string::npos) << c.from;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const std::string file = dir.Write("bad.yaml", text);
    const auto r = RunCommand(kTwin + " " + command + " " + file);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex(file + ":[0-9]+:[0-9]+: ")))
        << "no file:line:col in: " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
  }
}

TEST(Cli, DesignJsonHasTheDocumentedKeys) {
  const auto r = RunCommand(kTwin + " design " + SourcePath("scenes/nipvss.yaml") + " --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* key :
       {"Abar", "B1", "B2", "K", "K_d", "closed_loop_eigenvalues", "K_lqr", "Theta", "mu_star", "controllable"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["K_d"].size(), 3u);
  EXPECT_EQ(j["K"][0].size(), 8u);
  EXPECT_NEAR(j["K_lqr"][0][1].get<double>(), -25.5765, 0.5e-4);
  EXPECT_TRUE(j["controllable"].get<bool>());
}

// γ enters Theorem 1's bound: the design with another γ gives another μ*, not only
// the echoed key
TEST(Cli, SetOverridesReachTheDesign) {
  auto design = [](const std::string& set) {
    const auto r = RunCommand(kTwin + " design " + SourcePath("scenes/paper_section6.yaml") + " --json" + set, false);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output);
  };
  const nlohmann::json shipped = design(""), changed = design(" --set analysis.gamma=0.2");
  ASSERT_NE(shipped["gamma"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(changed["gamma"].get<double>(), 0.2);
  EXPECT_NE(changed["mu_star"].get<double>(), shipped["mu_star"].get<double>());
}

// the version has one source, CMake's project(VERSION)
TEST(Cli, VersionIsTheProjectsVersion) {
  std::smatch m;
  const std::string cmake = testing::ReadFile(SourcePath("CMakeLists.txt"));
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex("project\\(twin VERSION ([0-9.]+)")));
  const auto r = RunCommand(kTwin + " --version", false);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "twin " + m[1].str() + "\n");
}

TEST(Cli, BadScenesExitTwoWithLocation) {
  ExpectBadScenes("design", "scenes/paper_section6.yaml",
                  {
                      {"  N1: 3\n", "  N1: 3\n  N5: 1\n", "sampling.N5: unknown key"},
                      {"period_s: 0.8", "period_s: [0.8]", "sampling.period_s: expected a number"},
                      {"period_s: 0.8", "period_s: 0", "sampling.period_s: must be > 0"},
                      {"tau_ca_nominal_s: 1.56", "tau_ca_nominal_s: 0.5", "sampling.tau_ca_nominal_s:"},
                      {"B: [[0], [0.02]]", "B: [[0], [0]]", "plant: Assumption 1 fails"},
                  });
}

TEST(Cli, ValidatePrintsResolvedScene) {
  const auto r = RunCommand(kTwin + " validate " + SourcePath("scenes/nipvss.yaml"), false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["sampling"]["N1"].get<int>(), 2);
  EXPECT_EQ(j["plant"]["type"].get<std::string>(), "cart_pendulum");
}

TEST(Cli, UnknownOptionAndMissingFileExitTwo) {
  EXPECT_EQ(RunCommand(kTwin + " design --bogus x").exit_code, 2);
  const auto r = RunCommand(kTwin + " design /nonexistent/scene.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace twin

namespace twin {
namespace {

TEST(CliNetwork, Section6PatternRejectsOneInFour) {
  const auto r = testing::RunCommand(
      kTwin + " network " + testing::SourcePath("scenes/paper_section6.yaml") + " --samples 400 --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output)["sensor_to_controller"];
  EXPECT_EQ(j["rejected"].get<int>(), 100);
  EXPECT_DOUBLE_EQ(j["rejection_rate"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["delay_max_s"].get<double>(), 2.0);
}

TEST(CliNetwork, WrittenTraceReplaysToTheSameTrace) {
  testing::TempDir dir;
  const std::string scene = testing::SourcePath("scenes/nipvss.yaml");
  const std::string first = (dir.path() / "first.csv").string();
  const std::string second = (dir.path() / "second.csv").string();
  ASSERT_EQ(testing::RunCommand(kTwin + " network " + scene +
                                " --samples 300 --set network.sensor_to_controller.loss_probability=0.1 --out " + first)
                .exit_code,
            0);
  const auto r =
      testing::RunCommand(kTwin + " network " + scene + " --samples 300 --out " + second +
                          " --set 'network.sensor_to_controller={delay: {model: replay, file: " + first + "}}'" +
                          " --set 'network.controller_to_actuator={delay: {model: replay, file: " + first + "}}'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string a = testing::ReadFile(first), b = testing::ReadFile(second);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_NE(a.find("lost"), std::string::npos);
  EXPECT_EQ(a, b);
}

TEST(CliNetwork, BadNetworkParametersExitTwoWithLocation) {
  ExpectBadScenes("network", "scenes/paper_section6.yaml",
                  {
                      {"values_s: [0.5, 2.0, 1.0, 0.7]", "values_s: [0.5, -2.0]",
                       "network.sensor_to_controller.delay.values_s[1]: must be ≥ 0"},
                      {"min_s: 1.56, max_s: 1.64", "min_s: 1.64, max_s: 1.56",
                       "network.controller_to_actuator.delay.max_s: must be ≥ min_s"},
                      {"    receiver: reject_stale\n", "    receiver: reject_stale\n    loss_probability: 1.5\n",
                       "network.sensor_to_controller.loss_probability: must lie in [0, 1]"},
                      {"ordering: reject_stale", "ordering: lifo", "is not one of: reject_stale, fifo"},
                  });
  testing::TempDir dir;
  // a malformed trace is reported with its own line number
  const std::string trace = dir.Write("bad.csv", "k,delay_s\n0,0.1\n1,soon\n");
  const auto r =
      testing::RunCommand(kTwin + " network " + testing::SourcePath("scenes/nipvss.yaml") +
                          " --set 'network.sensor_to_controller.delay={model: replay, file: " + trace + "}'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(trace + ":3: delay_s must be"), std::string::npos) << r.output;
}

TEST(CliNetwork, UnwritableOutputExitsTwo) {
  const auto r = testing::RunCommand(kTwin + " network " + testing::SourcePath("scenes/nipvss.yaml") +
                                     " --out /nonexistent/dir/t.csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace twin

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

// The renderer's OSMesa and OpenCV's video and image I/O are modules opened on first
// use (engine/core/module.h): the executable does not link them, a command that does
// not render runs without them, and one that renders says which module is missing.
TEST(CliModules, OnlyACommandThatRendersOpensTheRendererModule) {
  const auto elf = testing::RunCommand("readelf -d " + kTwin);
  ASSERT_EQ(elf.exit_code, 0) << elf.output;
  EXPECT_NE(elf.output.find("libopencv_core"), std::string::npos) << elf.output;
  for (const char* lib : {"libOSMesa", "libopencv_videoio", "libopencv_imgcodecs", "libLLVM"})
    EXPECT_EQ(elf.output.find(lib), std::string::npos) << lib << " is linked:\n" << elf.output;
  testing::TempDir dir;
  const std::string scene = testing::SourcePath("scenes/nipvss.yaml");
  const std::string none = "TWIN_MODULE_DIR=" + (dir.path() / "none").string() + " ";
  EXPECT_EQ(testing::RunCommand(none + kTwin + " validate " + scene).exit_code, 0);
  const std::string truth = (dir.path() / "truth").string();
  const auto t =
      testing::RunCommand(none + kTwin + " run " + scene +
                          " --set simulation.duration_s=0.2 --set sensing.source=ground_truth --out " + truth);
  EXPECT_EQ(t.exit_code, 0) << t.output;
  const std::string out = (dir.path() / "camera").string();
  const auto r = testing::RunCommand(none + kTwin + " run " + scene + " --set simulation.duration_s=0.2 --out " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("libtwin_gl.so is not installed (looked in " + (dir.path() / "none").string()),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliVision, AMeasuredRunReplaysExactly) {
  testing::TempDir dir;
  const std::string scene = testing::SourcePath("scenes/nipvss.yaml");
  const std::string a = (dir.path() / "measured").string(), b = (dir.path() / "replayed").string();
  ASSERT_EQ(testing::RunCommand(kTwin + " run " + scene + " --set simulation.duration_s=1 --out " + a).exit_code, 0);
  const auto r = testing::RunCommand(
      kTwin + " run " + scene + " --set simulation.duration_s=1 --set 'vision.compute_time={mode: replay, file: " + a +
      "/compute_times.csv}' --out " + b);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::ReadFile(a + "/samples.csv"), testing::ReadFile(b + "/samples.csv"));
  EXPECT_EQ(testing::ReadFile(a + "/compute_times.csv"), testing::ReadFile(b + "/compute_times.csv"));
}

TEST(CliVision, FrameWritesAnImageWithTheDetectionDrawn) {
  testing::TempDir dir;
  const std::string png = (dir.path() / "frame.png").string();
  const auto r =
      testing::RunCommand(kTwin + " frame " + testing::SourcePath("scenes/nipvss.yaml") + " --t 0.5 --out " + png);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_EQ(img.cols, 659);
  ASSERT_EQ(img.rows, 494);
  // the drawn rod is green: count clearly green pixels
  int green = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      green += p[1] > 150 && p[0] < 110 && p[2] < 110;
    }
  EXPECT_GT(green, 200);
  EXPECT_EQ(testing::RunCommand(kTwin + " frame " + testing::SourcePath("scenes/paper_section6.yaml") + " --out " + png)
                .exit_code,
            2);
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

namespace twin {
namespace {

TEST(CliCalibrate, WritesTheShippedCalibrationAndTheSceneReadsIt) {
  TempDir dir;
  const std::string out = (dir.path() / "calib.yaml").string();
  const auto r = RunCommand(kTwin + " calibrate " + SourcePath("scenes/nipvss.yaml") + " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_LE(j["rms_reprojection_error_px"].get<double>(), 0.3);
  EXPECT_GE(j["views_used"].get<int>(), 20);
  // the shipped file is what the command writes for the shipped camera
  const vision::Calibration fresh = vision::ReadCalibration(out);
  const vision::Calibration shipped = vision::ReadCalibration(SourcePath("assets/calibration/acA640-120gm_4mm.yaml"));
  EXPECT_LE(cv::norm(fresh.K - shipped.K), 1e-6 * cv::norm(shipped.K));
  EXPECT_LE(cv::norm(fresh.D - shipped.D), 1e-6);
  EXPECT_LE(cv::norm(fresh.t - shipped.t), 1e-9);
  // a scene that names a missing or broken calibration is located, exit 2
  const std::string bad = dir.Write("broken.yaml", "%YAML:1.0\n---\nimage_width: 659\n");
  const auto v = RunCommand(kTwin + " validate " + SourcePath("scenes/nipvss.yaml") +
                            " --set 'vision.calibration={file: " + bad + "}'");
  EXPECT_EQ(v.exit_code, 2) << v.output;
  EXPECT_NE(v.output.find("vision.calibration.file: " + bad + ": camera_matrix: missing"), std::string::npos)
      << v.output;
  // an output folder that does not exist is named before any work
  const auto missing =
      RunCommand(kTwin + " calibrate " + SourcePath("scenes/nipvss.yaml") + " --out /nonexistent/c.yaml");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace twin

namespace twin {
namespace {

TEST(CliVisionCheck, ErrorsAreSmallStillAndLagHalfTheExposureMoving) {
  // before a plain wall: the shipped bench without its wall texture
  TempDir dir;
  std::ifstream in(SourcePath("assets/rig/nipvss.yaml"));
  std::string asset, line;
  while (std::getline(in, line))
    if (line.find("texture:") == std::string::npos) asset += line + "\n";
  const std::string plain = dir.Write("plain.yaml", asset);
  const auto r = RunCommand(kTwin + " vision-check " + SourcePath("scenes/nipvss.yaml") +
                            " --grid 5 --json --set plant.bodies.file=" + plain);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json rows = nlohmann::json::parse(r.output);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0]["condition"], "still");
  EXPECT_EQ(rows[0]["misses"], 0);
  EXPECT_LT(rows[0]["theta_rms_rad"].get<double>(), 1e-3);
  EXPECT_LT(rows[0]["alpha_rms_m"].get<double>(), 1e-3);
  // a frame integrates the exposure: against the trigger it lags by half of it,
  // θ̇ t_exp / 2 = 3 rad/s × 1.5 ms = 4.5 mrad
  EXPECT_EQ(rows[4]["condition"], "moving 1 m/s, 3 rad/s, against the trigger");
  EXPECT_NEAR(rows[4]["theta_bias_rad"].get<double>(), 3.0 * 0.003 / 2, 3e-4);
  EXPECT_LT(std::abs(rows[3]["theta_bias_rad"].get<double>()), 3e-4);  // none against mid-exposure
}

// The error budget: the effects switched on in turn, each row a measurement of its own
TEST(CliVisionCheck, TheBudgetSwitchesTheEffectsOnInTurn) {
  const auto r = RunCommand(kTwin + " vision-check " + SourcePath("scenes/nipvss.yaml") + " --grid 5 --budget --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json rows = nlohmann::json::parse(r.output);
  const std::vector<std::string> names = {
      "ideal",         "+ distortion", "+ defocus",      "+ sensor noise",
      "+ motion blur", "+ flicker",    "+ wall clutter", "+ calibration from rendered views"};
  ASSERT_EQ(rows.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(rows[i]["condition"], names[i]);
    EXPECT_EQ(rows[i]["misses"], 0) << names[i];
    EXPECT_LT(rows[i]["theta_rms_rad"].get<double>(), 3e-3) << names[i];
  }
  // the scene has no flicker and is in focus: those rows repeat the row before
  EXPECT_EQ(rows[2]["theta_rms_rad"], rows[1]["theta_rms_rad"]);
  EXPECT_EQ(rows[5]["theta_rms_rad"], rows[4]["theta_rms_rad"]);
  // the sub-frames also antialias: with them the angle error falls
  EXPECT_LT(rows[4]["theta_rms_rad"].get<double>(), rows[3]["theta_rms_rad"].get<double>());
}

// The shipped lab wall (a poster, a cable behind the rail) costs accuracy but no frame:
// where the cable lies behind the pivot the rod is still told from it by where it ends
TEST(CliVisionCheck, TheClutteredWallAddsErrorButLosesNoFrame) {
  // the grid of 9 has the cart at α = −0.3375 m, where the cable is behind the pivot
  const auto r = RunCommand(kTwin + " vision-check " + SourcePath("scenes/nipvss.yaml") + " --grid 9 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json rows = nlohmann::json::parse(r.output);
  ASSERT_EQ(rows.size(), 5u);
  for (const auto& row : rows) EXPECT_EQ(row["misses"], 0) << row["condition"];
  EXPECT_LT(rows[0]["theta_max_rad"].get<double>(), 0.01);  // without the end test: 0.31 rad onto the cable
  EXPECT_LT(rows[0]["theta_rms_rad"].get<double>(), 3e-3);
  EXPECT_LT(rows[0]["alpha_rms_m"].get<double>(), 1e-3);
}

}  // namespace
}  // namespace twin
