// Scenes a hostile user writes: each is rejected by `twin validate` with its
// location and exit code 2, and `twin run` agrees; or it runs to a status. Each case
// here crashed, exited 1, passed validate and failed run, or was silently accepted
// before.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "engine/scene/scene.h"
#include "scene_test_util.h"

namespace twin {
namespace {

using testing::RunCommand;
using testing::SourcePath;
using testing::TempDir;

const std::string kTwin = TWIN_BINARY;

// validate and a short run both exit 2 with file:line:col (or --set) and `expect`;
// the run's output folder is not created
void ExpectRejected(const std::string& scene_text, const std::string& expect, const std::string& extra = "",
                    bool short_run = true) {
  TempDir dir;
  const std::string file = dir.Write("scene.yaml", scene_text);
  const std::string out = (dir.path() / "out").string();
  const std::string run = "run " + file + " --out " + out + (short_run ? " --set simulation.duration_s=0.3" : "");
  for (const std::string& command : {"validate " + file, run}) {
    const auto r = RunCommand(kTwin + " " + command + extra);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("(" + file + ":[0-9]+:[0-9]+|--set [a-z_.]+): ")))
        << "no location in: " << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << command << " created its output folder";
  }
}

// a shipped scene's text, its asset paths made absolute (it is written elsewhere)
std::string Shipped(const std::string& name) {
  std::string text = testing::ReadFile(SourcePath("scenes/" + name));
  for (size_t at = text.find("../assets/"); at != std::string::npos; at = text.find("../assets/", at))
    text.replace(at, 3, SourcePath(""));
  return text;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(Reliability, PeriodsBeyondWholeNanosecondsAreRejected) {
  // was: validate passed, run overflowed the tick arithmetic and crashed
  ExpectRejected(Replace(Shipped("paper_section6.yaml"), "period_s: 0.8", "period_s: 1e10"), "sampling.period_s: must be at most 1e6 s");
  ExpectRejected(Shipped("paper_section6.yaml"), "simulation.duration_s: must be at most 1e9 s", " --set simulation.duration_s=1e12");
}

TEST(Reliability, AliasBombsAreRefusedAtOnce) {
  // was: validate walked the expanded tree, 10x per level (35 s at 8 levels, minutes at
  // 9), deaf to SIGTERM until done
  std::string bomb = "x0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int level = 1; level <= 9; ++level) {
    const std::string prev = "*a" + std::to_string(level - 1);
    bomb += "x" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i) bomb += (i ? ", " : "") + prev;
    bomb += "]\n";
  }
  ExpectRejected(Shipped("paper_section6.yaml") + bomb, "more than 200000 values (with its YAML aliases expanded)");
  // a rig asset too
  TempDir dir;
  const std::string rig = dir.Write("rig.yaml", bomb);
  const auto bombed = RunCommand(kTwin + " validate " + SourcePath("scenes/nipvss.yaml") + " --set 'plant.bodies={file: " +
                                 rig + "}'");
  EXPECT_EQ(bombed.exit_code, 2) << bombed.output;
  EXPECT_NE(bombed.output.find(rig + ":"), std::string::npos) << bombed.output;
  EXPECT_NE(bombed.output.find("more than 200000 values"), std::string::npos) << bombed.output;
  // an alias that a scene can use stays allowed
  const std::string aliased = Replace(Shipped("paper_section6.yaml"), "  N1: 3\n", "  N1: &n 3\n");
  const auto r = RunCommand(kTwin + " validate " + dir.Write("aliased.yaml", aliased));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(Reliability, FilesBeyondTheirBoundAreRefusedBeforeTheyAreParsed) {
  // was: a 59 MB rig file took 28 s and 3.3 GB to parse before its size was refused
  const std::string padding = "# " + std::string(2'000'000, '.') + "\n";
  ExpectRejected(Shipped("paper_section6.yaml") + padding, "a scene or rig file is at most 2000000 bytes");
  TempDir dir;
  const std::string rig = dir.Write("rig.yaml", padding);
  const auto r = RunCommand(kTwin + " validate " + SourcePath("scenes/nipvss.yaml") + " --set 'plant.bodies={file: " +
                            rig + "}'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(rig + ":1:1: the file holds 2000003 bytes"), std::string::npos) << r.output;
}

TEST(Reliability, ComplexKeysDuplicateKeysAndSecondDocumentsAreErrors) {
  const std::string scene = Shipped("paper_section6.yaml");
  ExpectRejected(scene + "? [a, b]\n: 1\n", "a key must be a plain name");
  ExpectRejected(scene + "[1, 2]: 3\n", "a key must be a plain name");
  ExpectRejected(Replace(scene, "  N1: 3\n", "  N1: 3\n  N1: 4\n"), "duplicate key 'N1' (first at line");
  ExpectRejected(scene + "---\nplant: {type: lti}\n", "a scene is one YAML document");
}

TEST(Reliability, LongValuesAreCutInMessages) {
  const std::string value(10000, 'x');
  TempDir dir;
  const std::string file = dir.Write("scene.yaml", Replace(Shipped("paper_section6.yaml"), "type: lti", "type: " + value));
  const auto r = RunCommand(kTwin + " validate " + file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("(10000 characters)"), std::string::npos) << r.output.substr(0, 300);
  EXPECT_LT(r.output.size(), 400u);
}

TEST(Reliability, DistributionsWithoutMassInTheirBoundsAreRejected) {
  const std::string scene = Shipped("nipvss.yaml");
  ExpectRejected(scene, "holds 0 of the normal law",
                 " --set 'network.sensor_to_controller.delay={model: truncated_normal, mean_s: 0.001, std_s: 0.0001, min_s: 0.5, max_s: 0.6}'");
  ExpectRejected(scene, "of the lognormal law",
                 " --set 'network.sensor_to_controller.jitter={model: lognormal, mean_s: 0.001, std_s: 0.0001, min_s: 100, max_s: 101}'");
}

TEST(Reliability, ReplayedTracesMustCoverTheRun) {
  TempDir dir;
  const std::string trace = dir.Write("short.csv", "k,delay_s\n0,0.001\n1,0.002\n");
  ExpectRejected(Shipped("paper_section6.yaml"), "the trace has no row for k = 2; the run needs k = 0..50",
                 " --set 'network.sensor_to_controller.delay={model: replay, file: " + trace + "}'", false);
}

// was: a run held every row of the file (10^7 rows: 750 MB), not just the ones it replays
TEST(Reliability, AReplayHoldsOnlyTheRowsItsRunReplays) {
  TempDir dir;
  std::string text = "k,delay_s\n";
  for (int k = 0; k < 100000; ++k) text += std::to_string(k) + ",0.001\n";
  const std::string trace = dir.Write("long.csv", text);
  const engine::Scene s = engine::LoadScene(SourcePath("scenes/nipvss.yaml"),
                            {"simulation.duration_s=1", "network.sensor_to_controller.delay={model: replay, file: " +
                                                            trace + "}"});
  const auto& replay = std::get<network::ReplayDelay>(s.network.sensor_to_controller.channel.delay);
  EXPECT_EQ(replay.trace->size(), 51u);  // k = 0 .. 50 at Δ = 20 ms
}

TEST(Reliability, LtiPlantsAreBounded) {
  std::string row = "[0", A = "[", B = "[";
  for (int j = 1; j < 41; ++j) row += ", 0";
  row += "]";
  for (int i = 0; i < 41; ++i) {
    A += std::string(i ? ", " : "") + row;
    B += std::string(i ? ", " : "") + "[1]";
  }
  A += "]";
  B += "]";
  // a 41-state plant (the design's dense matrix functions grow as n³)
  std::string text = "plant: {type: lti, A: " + A + ", B: " + B + "}\nsampling: {period_s: 0.1, N1: 1, N2: 1, tau_ca_nominal_s: 0.05}\n"
                     "controller: {design: gain, gain: [[0]]}\n";
  ExpectRejected(text, "at most 40 states");
}

TEST(Reliability, AZeroSensorDelayRunsAndUsesTheMeasurementOneUpdateLater) {
  // was: `prediction horizon d = -1` and exit 2 from run after validate passed
  TempDir dir;
  const std::string out = (dir.path() / "out").string();
  const auto r = RunCommand(kTwin + " run " + SourcePath("scenes/paper_section6.yaml") + " --out " + out +
                            " --set 'network.sensor_to_controller.delay={model: constant, value_s: 0}'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = testing::ReadFile(out + "/samples.csv");
  // row k = 5 used x(s_4): d = 0
  EXPECT_NE(csv.find("\n5,4,"), std::string::npos);
}

TEST(Reliability, AVideoIntoAMissingFolderNamesItAndCreatesNothing) {
  TempDir dir;
  const std::string out = (dir.path() / "out").string();
  const auto r = RunCommand(kTwin + " run " + SourcePath("scenes/nipvss.yaml") + " --out " + out +
                            " --set simulation.duration_s=0.2 --video /nonexistent/dir/v.mp4");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the folder /nonexistent/dir does not exist"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("H.264"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Reliability, AFrameNeverTakenIsNotDetected) {
  TempDir dir;
  const std::string out = (dir.path() / "out").string();
  const auto r = RunCommand(kTwin + " run " + SourcePath("scenes/bench_nipvss.yaml") + " --out " + out +
                            " --set simulation.duration_s=0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = testing::ReadFile(out + "/samples.csv");
  // the last row is s_K = 0.1 s: its exposure would end after the run
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  ASSERT_EQ(last.rfind("5,0.1,", 0), 0u) << last;
  // detected is the 6th flag from the end: detected,sc_lost,sc_rejected,ca_lost,ca_rejected,beyond_N1
  EXPECT_NE(last.find(",0,0,0,0,0,0\n"), std::string::npos) << last;
}

}  // namespace
}  // namespace twin
