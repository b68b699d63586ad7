// A seeded mutation driver over the files a scene names (docs/resources.md): mutants of
// the shipped cluttered rig (its YAML edited, its clutter repeated), of its OBJ cart
// mesh (numbers to extremes, indices out of range, lines deleted or repeated,
// truncation, stray bytes), of its binary STL clutter (the triangle count, NaN
// coordinates, truncation, flipped bytes), of its PNG wall texture (the header's size,
// bit depth and colour type, chunk lengths, with and without a fixed CRC, truncation)
// and of the calibration file go through what `twin validate` and a 0.3 s `twin run`
// do. No mutant may crash, hang or fail internally (exit 1); every rejection names its
// location (exit 2); each case stays within a budget of time and of the process's peak
// memory (scaled under the sanitizers, which slow and grow every allocation).
//
// The corpus is generated from seed 1 (TWIN_ASSET_MUTANTS sets how many, default 250);
// a mutant that fails is named with its kind and number.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/loop/closed_loop.h"
#include "engine/scene/scene.h"
#include "fuzz_util.h"
#include "scene_test_util.h"

namespace twin::engine {
namespace {

using namespace fuzz;
using twin::testing::ReadFile;
using twin::testing::SourcePath;
using twin::testing::TempDir;

#if defined(__SANITIZE_ADDRESS__)
constexpr double kBudgetS = 20.0, kBudgetMB = 2048;
#else
constexpr double kBudgetS = 2.0, kBudgetMB = 512;
#endif

std::string MutateRig(const std::string& rig, core::Rng& rng) {
  if (Pick(rng, 4) != 0) return Mutate(rig, rng);
  // the clutter entry repeated: around the bound on its count
  const size_t at = rig.find("  - mesh:");
  std::string entry = rig.substr(at), text = rig.substr(0, at);
  for (size_t i = 0, n = 1 + Pick(rng, 100); i < n; ++i) text += entry;
  return text;
}

std::string MutateObj(const std::string& obj, core::Rng& rng) {
  static const char* kNumbers[] = {"nan", "1e308", "-1e308", "inf", "0", "1e-320", "99999999", "-99999999", "abc", ""};
  std::vector<std::string> lines = Lines(obj);
  for (int e = 0, edits = 1 + static_cast<int>(Pick(rng, 3)); e < edits && !lines.empty(); ++e) {
    const size_t i = Pick(rng, lines.size());
    std::string& line = lines[i];
    switch (Pick(rng, 6)) {
      case 0: lines.erase(lines.begin() + static_cast<long>(i)); break;
      case 1: lines.insert(lines.begin() + static_cast<long>(i), line); break;
      case 2:
      case 3: {  // one number of the line replaced
        const size_t space = line.rfind(' ');
        if (space != std::string::npos) line = line.substr(0, space + 1) + kNumbers[Pick(rng, std::size(kNumbers))];
        break;
      }
      case 4: return Join(lines).substr(0, Pick(rng, Join(lines).size() + 1));
      case 5: line.insert(Pick(rng, line.size() + 1), 1, static_cast<char>(Pick(rng, 256))); break;
    }
  }
  return Join(lines);
}

void PutU32(std::string& bytes, size_t at, std::uint32_t v) {
  if (at + 4 <= bytes.size()) std::memcpy(&bytes[at], &v, 4);
}

std::string MutateStl(std::string stl, core::Rng& rng) {
  static const std::uint32_t kCounts[] = {0, 1, 107, 109, 0xFFFFFFFF, 2'000'001, 50'000'000};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  switch (Pick(rng, 4)) {
    case 0: PutU32(stl, 80, kCounts[Pick(rng, std::size(kCounts))]); break;
    case 1: {
      std::uint32_t bits;
      std::memcpy(&bits, &nan, 4);
      PutU32(stl, 84 + 50 * Pick(rng, 100) + 12 + 4 * Pick(rng, 9), bits);
      break;
    }
    case 2: stl.resize(Pick(rng, stl.size() + 1)); break;
    case 3:
      for (size_t n = 1 + Pick(rng, 8); n-- > 0;) stl[Pick(rng, stl.size())] = static_cast<char>(Pick(rng, 256));
      break;
  }
  return stl;
}

std::uint32_t Crc32(const std::string& bytes, size_t from, size_t to) {
  std::uint32_t crc = 0xFFFFFFFF;
  for (size_t i = from; i < to; ++i) {
    crc ^= static_cast<unsigned char>(bytes[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::uint32_t BigEndian(std::uint32_t v) { return __builtin_bswap32(v); }

// IHDR is bytes 8..32: its length, "IHDR", width, height, bit depth, colour type, ...,
// and its CRC at 29
std::string MutatePng(std::string png, core::Rng& rng) {
  static const std::uint32_t kSides[] = {0, 1, 2, 8192, 8193, 16385, 0x7FFFFFFF, 0xFFFFFFFF, 100000};
  switch (Pick(rng, 5)) {
    case 0: PutU32(png, 16 + 4 * Pick(rng, 2), BigEndian(kSides[Pick(rng, std::size(kSides))])); break;
    case 1: png[24 + Pick(rng, 2)] = static_cast<char>(std::vector<int>{0, 1, 3, 5, 7, 16, 32, 255}[Pick(rng, 8)]); break;
    case 2: PutU32(png, 8 + 25 * Pick(rng, 2), BigEndian(static_cast<std::uint32_t>(rng.Next()))); break;
    case 3: png.resize(Pick(rng, png.size() + 1)); break;
    case 4: png[Pick(rng, png.size())] = static_cast<char>(Pick(rng, 256)); break;
  }
  if (Pick(rng, 2) && png.size() >= 33) PutU32(png, 29, BigEndian(Crc32(png, 12, 29)));  // past the CRC check
  return png;
}

struct Asset {
  const char* kind;
  const char* path;  // under assets/
  std::string (*mutate)(std::string, core::Rng&);
};

TEST(AssetFuzz, MutatedAssetsAreRejectedWithALocationOrRunWithinBudget) {
  const char* env = std::getenv("TWIN_ASSET_MUTANTS");
  const int mutants = env ? std::atoi(env) : 250;
  const Asset assets[] = {
      {"rig", "rig/nipvss_cluttered.yaml", [](std::string t, core::Rng& r) { return MutateRig(t, r); }},
      {"obj", "meshes/cart_belt_clamp.obj", [](std::string t, core::Rng& r) { return MutateObj(t, r); }},
      {"stl", "meshes/power_supply.stl", [](std::string t, core::Rng& r) { return MutateStl(std::move(t), r); }},
      {"png", "textures/lab_wall.png", [](std::string t, core::Rng& r) { return MutatePng(std::move(t), r); }},
      {"calibration", "calibration/acA640-120gm_4mm.yaml", [](std::string t, core::Rng& r) { return Mutate(t, r); }}};
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "scenes");
  std::filesystem::copy(SourcePath("assets"), dir.path() / "assets", std::filesystem::copy_options::recursive);
  const std::string scene = dir.Write("scenes/nipvss.yaml", ReadFile(SourcePath("scenes/nipvss.yaml")));
  const std::vector<std::string> rig = {"plant.bodies.file=../assets/rig/nipvss_cluttered.yaml"};
  core::Rng rng(1, "fuzz/assets");
  std::map<std::string, int> outcomes;
  for (int n = 0; n < mutants; ++n) {
    const Asset& a = assets[static_cast<size_t>(n) % std::size(assets)];
    const std::filesystem::path file = dir.path() / "assets" / a.path;
    const std::string original = ReadFile(SourcePath(std::string("assets/") + a.path));
    std::ofstream(file, std::ios::binary) << a.mutate(original, rng);
    const auto start = std::chrono::steady_clock::now();
    std::string failure, outcome;
    try {
      LoadScene(scene, rig);
      std::vector<std::string> run_overrides = rig;
      run_overrides.push_back("simulation.duration_s=0.3");
      const Scene run = LoadScene(scene, run_overrides);
      const RunResult r = RunClosedLoop(run, RunOptions{});
      outcome = std::string(a.kind) + ": validates, run ends " + ToString(r.status);
    } catch (const core::UserError& e) {
      if (Located(e.what(), scene)) {
        outcome = std::string(a.kind) + ": exit 2 with a location";
      } else {
        failure = std::string("exit 2 without a location: ") + e.what();
      }
    } catch (const std::exception& e) {
      failure = std::string("an internal failure (exit 1): ") + e.what();
    }
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double peak_mb = static_cast<double>(usage.ru_maxrss) / 1024;
    if (failure.empty() && (took_s > kBudgetS || peak_mb > kBudgetMB))
      failure = "over budget: " + std::to_string(took_s) + " s, peak " + std::to_string(peak_mb) + " MB";
    ++outcomes[failure.empty() ? outcome : "failed"];
    if (!failure.empty()) ADD_FAILURE() << a.kind << " mutant " << n << ": " << failure;
    std::ofstream(file, std::ios::binary) << original;
  }
  EXPECT_EQ(PrintOutcomes(outcomes), mutants);
  for (const Asset& a : assets) {  // each kind's mutations do break its files, and some still run
    EXPECT_GT(outcomes[std::string(a.kind) + ": exit 2 with a location"], 0) << a.kind;
  }
}

}  // namespace
}  // namespace twin::engine
