// The `twin` binary as a user runs it: exit codes, error messages, JSON output.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "scene_test_util.h"

namespace twin {
namespace {

using testing::RunCommand;
using testing::SourcePath;
using testing::TempDir;

const std::string kTwin = TWIN_BINARY;

TEST(Cli, DesignJsonHasTheDocumentedKeys) {
  const auto r = RunCommand(kTwin + " design " + SourcePath("scenes/nipvss.yaml") + " --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* key : {"Abar", "B1", "B2", "K", "K_d", "closed_loop_eigenvalues", "K_lqr", "Theta", "mu_star", "controllable"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["K_d"].size(), 3u);
  EXPECT_EQ(j["K"][0].size(), 8u);
  EXPECT_NEAR(j["K_lqr"][0][1].get<double>(), -25.5765, 0.5e-4);
  EXPECT_TRUE(j["controllable"].get<bool>());
}

TEST(Cli, SetOverridesReachTheDesign) {
  const auto r = RunCommand(kTwin + " design " + SourcePath("scenes/paper_section6.yaml") +
                            " --json --set analysis.gamma=0.2", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.output)["gamma"].get<double>(), 0.2);
}

TEST(Cli, BadScenesExitTwoWithLocation) {
  TempDir dir;
  const std::string good = testing::ReadFile(SourcePath("scenes/paper_section6.yaml"));
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"  N1: 3\n", "  N1: 3\n  N5: 1\n", "sampling.N5: unknown key"},
      {"period_s: 0.8", "period_s: [0.8]", "sampling.period_s: expected a number"},
      {"period_s: 0.8", "period_s: 0", "sampling.period_s: must be > 0"},
      {"tau_ca_nominal_s: 1.56", "tau_ca_nominal_s: 0.5", "sampling.tau_ca_nominal_s:"},
      {"B: [[0], [0.02]]", "B: [[0], [0]]", "plant: Assumption 1 fails"},
  };
  for (const Case& c : cases) {
    std::string text = good;
    ASSERT_NE(text.find(c.from), std::string::npos) << c.from;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const std::string file = dir.Write("bad.yaml", text);
    const auto r = RunCommand(kTwin + " design " + file);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(file + ":"), std::string::npos) << "no file:line:col in: " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
  }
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
