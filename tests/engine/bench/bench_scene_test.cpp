// A bench's scene by content (bench_scene.h): SHA-256 on known messages, the same
// files at another path the same scene, a key or a file that differs named, and what a
// shard carries read back as the merge reads it.
#include "engine/bench/bench_scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/bench/bench.h"
#include "scene_test_util.h"

namespace twin::engine {
namespace {

using twin::testing::SourcePath;

// the FIPS 180-2 examples
TEST(BenchScene, Sha256OfKnownMessages) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

// A scene is its content: the same files at another path are the same scene; a key or
// a file's byte that differs is another, named; what a shard carries reads back as the
// aggregates' scene
TEST(BenchScene, IdentifiedByContentNotPath) {
  twin::testing::TempDir dir;
  namespace fs = std::filesystem;
  fs::copy(SourcePath("scenes"), dir.path() / "scenes", fs::copy_options::recursive);
  fs::copy(SourcePath("assets"), dir.path() / "assets", fs::copy_options::recursive);
  const std::vector<std::string> set = {"bench.seeds=3"};
  const BenchScene here = DescribeBenchScene(LoadScene(SourcePath("scenes/nipvss.yaml"), set));
  const BenchScene there = DescribeBenchScene(LoadScene((dir.path() / "scenes/nipvss.yaml").string(), set));
  EXPECT_EQ(here.sha256, there.sha256);
  EXPECT_EQ(here.sha256.size(), 64u);
  EXPECT_NE(here.resolved.dump(), there.resolved.dump());  // the paths differ
  EXPECT_TRUE(IdentityDifferences(here.identity, there.identity).empty());

  {
    std::ofstream calibration(dir.path() / "assets/calibration/acA640-120gm_4mm.yaml", std::ios::app);
    calibration << "# one more line\n";
  }
  const BenchScene edited =
      DescribeBenchScene(LoadScene((dir.path() / "scenes/nipvss.yaml").string(), {"bench.seeds=4"}));
  EXPECT_NE(edited.sha256, here.sha256);
  const std::vector<std::string> d = IdentityDifferences(edited.identity, here.identity);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0], "bench.seeds: 4 here, 3 there");
  EXPECT_EQ(d[1], "vision.calibration.file: another file's content");

  const BenchScene back = BenchSceneFromJson(nlohmann::json(BenchSceneToJson(here)), "bench_meta.json");
  EXPECT_EQ(back.sha256, here.sha256);
  EXPECT_EQ(back.name, "nipvss.yaml");
  EXPECT_EQ(back.duration_s, here.duration_s);
  EXPECT_EQ(back.bench.seeds, 3);
  EXPECT_EQ(back.bench.controllers, here.bench.controllers);
  EXPECT_EQ(BenchJobs(back.bench).size(), BenchJobs(here.bench).size());
}

}  // namespace
}  // namespace twin::engine
