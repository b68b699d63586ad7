#include "engine/scene/scene.h"

#include <gtest/gtest.h>

#include "scene_test_util.h"

namespace twin::engine {
namespace {

using twin::testing::SourcePath;
using twin::testing::TempDir;

const char* kMinimal = R"(plant:
  type: lti
  A: [[0, 1], [0, 0]]
  B: [[0], [1]]
sampling:
  period_s: 0.1
  N1: 1
  N2: 1
  tau_ca_nominal_s: 0.05
controller:
  design: reduced
  poles: [0.5, 0.6]
)";

// replaces the first occurrence of `from` in the minimal scene
std::string Edit(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

std::string LoadError(const std::string& text, const std::vector<std::string>& overrides = {}) {
  TempDir dir;
  const std::string file = dir.Write("scene.yaml", text);
  try {
    LoadScene(file, overrides);
  } catch (const SceneError& e) {
    std::string what = e.what();
    return what.substr(what.find("scene.yaml") == std::string::npos ? 0 : what.find("scene.yaml"));
  }
  return "no error";
}

TEST(Scene, ShippedScenesLoad) {
  const Scene nip = LoadScene(SourcePath("scenes/nipvss.yaml"));
  EXPECT_NE(nip.cart_pendulum(), nullptr);
  EXPECT_NEAR(nip.design.plant.A(3, 1), 29.43, 0.005);
  EXPECT_EQ(nip.design.controller.poles.size(), 8u);
  const Scene s6 = LoadScene(SourcePath("scenes/paper_section6.yaml"));
  EXPECT_EQ(s6.design.sampling.N1, 3);
  EXPECT_EQ(s6.simulation.initial_state, (std::vector<double>{3, -5}));
}

TEST(Scene, MinimalSceneFillsDefaults) {
  TempDir dir;
  const Scene s = LoadScene(dir.Write("scene.yaml", kMinimal));
  EXPECT_EQ(s.simulation.initial_state, (std::vector<double>{0, 0}));
  EXPECT_FALSE(s.design.baseline.enabled);
  EXPECT_DOUBLE_EQ(s.design.analysis.epsilon, 1.0);
}

TEST(Scene, UnknownKeyNamesLineColumnAndPath) {
  const std::string e = LoadError(Edit("  N1: 1\n", "  N1: 1\n  N3: 4\n"));
  EXPECT_EQ(e.rfind("scene.yaml:8:3: sampling.N3: unknown key 'N3'", 0), 0u) << e;
}

TEST(Scene, WrongTypeIsAnError) {
  const std::string e = LoadError(Edit("period_s: 0.1", "period_s: fast"));
  EXPECT_EQ(e.rfind("scene.yaml:6:13: sampling.period_s: expected a finite number, got 'fast'", 0), 0u) << e;
}

TEST(Scene, NonPositivePeriodIsAnError) {
  const std::string e = LoadError(Edit("period_s: 0.1", "period_s: -0.1"));
  EXPECT_NE(e.find("scene.yaml:6:13: sampling.period_s: must be > 0"), std::string::npos) << e;
}

TEST(Scene, NominalDelayOutsideEquation5IsAnError) {
  const std::string e = LoadError(Edit("tau_ca_nominal_s: 0.05", "tau_ca_nominal_s: 0.25"));
  EXPECT_NE(e.find("scene.yaml:9:21: sampling.tau_ca_nominal_s:"), std::string::npos) << e;
  EXPECT_NE(e.find("(5)"), std::string::npos) << e;
}

TEST(Scene, UncontrollablePairIsAnError) {
  const std::string e = LoadError(Edit("B: [[0], [1]]", "B: [[0], [0]]"));
  EXPECT_NE(e.find("scene.yaml:2:3: plant: Assumption 1 fails"), std::string::npos) << e;
}

TEST(Scene, MissingRequiredKeyIsAnError) {
  const std::string e = LoadError(Edit("  N2: 1\n", ""));
  EXPECT_NE(e.find("sampling: missing required key 'N2'"), std::string::npos) << e;
}

TEST(Scene, WrongPoleCountNamesTheController) {
  const std::string e = LoadError(Edit("poles: [0.5, 0.6]", "poles: [0.5]"));
  EXPECT_NE(e.find("controller: "), std::string::npos) << e;
  EXPECT_NE(e.find("needs 2 poles"), std::string::npos) << e;
}

TEST(Scene, SetOverridesAValueAndIsNamedInErrors) {
  TempDir dir;
  const std::string file = dir.Write("scene.yaml", kMinimal);
  const Scene s = LoadScene(file, {"sampling.period_s=0.2", "simulation.seed=7"});
  EXPECT_DOUBLE_EQ(s.design.sampling.period_s, 0.2);
  EXPECT_EQ(s.simulation.seed, 7u);
  try {
    LoadScene(file, {"sampling.period_s=0"});
    FAIL() << "expected an error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set sampling.period_s: sampling.period_s: must be > 0", 0), 0u)
        << e.what();
  }
  EXPECT_THROW(LoadScene(file, {"sampling.period_s"}), SceneError);
  EXPECT_THROW(LoadScene(file, {"sampling.period_s.x=1"}), SceneError);
}

TEST(Scene, SyntaxErrorNamesLine) {
  const std::string e = LoadError("plant:\n  type: [lti\n");
  EXPECT_EQ(e.rfind("scene.yaml:3:1: YAML syntax error", 0), 0u) << e;
}

}  // namespace
}  // namespace twin::engine
