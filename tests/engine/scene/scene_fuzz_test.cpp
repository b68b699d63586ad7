// A seeded mutation driver over the scene loader and the closed loop: mutants of the
// shipped scenes (deleted lines, values of another type, extreme numbers, duplicate
// keys, truncation, bad indentation, aliases, stray characters) go through what
// `twin validate` and a 0.3 s `twin run` do. No mutant may crash, hang or fail
// internally (exit 1); every rejection names its location (exit 2); validate and
// run agree: a scene that validates runs to a status.
//
// A second driver does the same for the trace reader: mutants of a recorded trace
// (rows deleted or repeated, cells of another type, extreme or negative delays, missing
// or extra columns, a broken header, truncation, CR line ends, binary bytes) replayed by
// a scene on both channels: each either replays to a status or is rejected naming the
// trace file and, for a bad row, its line.
//
// The corpus is generated from seed 1 (TWIN_FUZZ_MUTANTS sets how many, default
// 1200), so it is the same in every run; a mutant that ever fails is printed whole.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>

#include "engine/core/random.h"
#include "engine/loop/closed_loop.h"
#include "engine/scene/scene.h"
#include "fuzz_util.h"
#include "scene_test_util.h"

namespace twin::engine {
namespace {

using twin::testing::ReadFile;
using twin::testing::SourcePath;
using twin::testing::TempDir;
using namespace fuzz;

// the mutants go to DIR/scenes/, with the assets the shipped scenes refer to in DIR/assets/
void CopySceneData(const TempDir& dir) {
  std::filesystem::create_directories(dir.path() / "scenes");
  std::filesystem::copy(SourcePath("assets"), dir.path() / "assets", std::filesystem::copy_options::recursive);
}

TEST(SceneFuzz, MutantsAreRejectedWithALocationOrRun) {
  const char* env = std::getenv("TWIN_FUZZ_MUTANTS");
  const int mutants = env ? std::atoi(env) : 1200;
  const std::vector<std::string> seeds = {"nipvss.yaml", "paper_section6.yaml", "bench_nipvss.yaml",
                                          "bench_nipvss_fast.yaml"};
  std::vector<std::string> texts;
  for (const std::string& s : seeds) texts.push_back(ReadFile(SourcePath("scenes/" + s)));
  TempDir dir;
  CopySceneData(dir);
  core::Rng rng(1, "fuzz/scenes");
  std::map<std::string, int> outcomes;
  for (int n = 0; n < mutants; ++n) {
    const std::string text = Mutate(texts[static_cast<size_t>(n) % texts.size()], rng);
    const std::string file = dir.Write("scenes/mutant.yaml", text);
    std::string failure;
    try {
      LoadScene(file);
      const Scene run = LoadScene(file, {"simulation.duration_s=0.3"});
      RunOptions o;
      o.controller = run.simulation.controller;
      const RunResult r = RunClosedLoop(run, o);
      ++outcomes[std::string("validates, run ends ") + ToString(r.status)];
    } catch (const core::UserError& e) {
      if (Located(e.what(), file)) {
        ++outcomes["exit 2 with a location"];
      } else {
        failure = std::string("exit 2 without a location: ") + e.what();
      }
    } catch (const std::exception& e) {
      failure = std::string("an internal failure (exit 1): ") + e.what();
    }
    if (!failure.empty()) {
      ++outcomes["failed"];
      ADD_FAILURE() << "mutant " << n << ": " << failure << "\n--- mutant ---\n" << text;
    }
  }
  EXPECT_EQ(PrintOutcomes(outcomes), mutants);
  EXPECT_GT(outcomes["exit 2 with a location"], mutants / 4);  // the mutations do break scenes
}

std::string MutateTrace(const std::string& trace, core::Rng& rng) {
  static const char* kCells[] = {"1e308", "-1e308", "-0.001",  "nan",  "inf",    "-inf",  "",
                                 "abc",   "lost",   "LOST",    "0x10", "1e-320", "3.2e7", "9223372036854775807",
                                 "-1",    "0.5.5",  " 0.001 ", "1,2"};
  std::vector<std::string> lines = Lines(trace);
  const int edits = 1 + static_cast<int>(Pick(rng, 3));
  for (int e = 0; e < edits && !lines.empty(); ++e) {
    const size_t i = Pick(rng, lines.size());
    std::string& line = lines[i];
    switch (Pick(rng, 8)) {
      case 0: lines.erase(lines.begin() + static_cast<long>(i)); break;
      case 1: lines.insert(lines.begin() + static_cast<long>(i), line); break;  // a repeated k
      case 2:
      case 3: {  // one cell replaced
        std::vector<std::string> cells;
        std::stringstream in(line);
        for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
        if (cells.empty()) break;
        cells[Pick(rng, cells.size())] = kCells[Pick(rng, std::size(kCells))];
        line.clear();
        for (size_t c = 0; c < cells.size(); ++c) line += (c ? "," : "") + cells[c];
        break;
      }
      case 4:
        line += Pick(rng, 2) ? ",extra" : "";
        if (line.find(',') != std::string::npos && Pick(rng, 2)) line.erase(line.rfind(','));
        break;
      case 5: {
        std::string text = Join(lines);
        return text.substr(0, Pick(rng, text.size() + 1));  // truncated
      }
      case 6: line += "\r"; break;
      case 7: line.insert(Pick(rng, line.size() + 1), 1, static_cast<char>(Pick(rng, 256))); break;
    }
  }
  return Join(lines);
}

TEST(TraceFuzz, MutatedTracesReplayOrAreRejectedNamingTheFileAndLine) {
  const char* env = std::getenv("TWIN_FUZZ_MUTANTS");
  const int mutants = (env ? std::atoi(env) : 1200) / 3;
  // a recorded trace of both channels, long enough for a 0.3 s run at Δ = 20 ms
  std::string trace = "channel,k,delay_s\n";
  core::Rng draw(2, "fuzz/trace");
  for (const char* channel : {"sensor_to_controller", "controller_to_actuator"}) {
    for (int k = 0; k < 40; ++k) {
      trace += std::string(channel) + "," + std::to_string(k) + "," +
               (draw.Next() % 10 == 0 ? std::string("lost") : "0.00" + std::to_string(1 + draw.Next() % 9));
      trace += "\n";
    }
  }
  TempDir dir;
  CopySceneData(dir);
  const std::string scene = dir.Write("scenes/scene.yaml", ReadFile(SourcePath("scenes/nipvss.yaml")));
  const std::vector<std::string> replay = {
      "sensing.source=ground_truth", "simulation.duration_s=0.3",
      "network.sensor_to_controller={delay: {model: replay, file: " + (dir.path() / "trace.csv").string() + "}}",
      "network.controller_to_actuator={delay: {model: replay, file: " + (dir.path() / "trace.csv").string() + "}}"};
  const std::regex located((dir.path() / "trace.csv").string() + R"((:[0-9]+)?: )");
  core::Rng rng(1, "fuzz/traces");
  std::map<std::string, int> outcomes;
  for (int n = 0; n < mutants; ++n) {
    const std::string text = MutateTrace(trace, rng);
    dir.Write("trace.csv", text);
    std::string failure;
    try {
      const Scene run = LoadScene(scene, replay);
      RunOptions o;
      o.controller = run.simulation.controller;
      ++outcomes[std::string("replays, run ends ") + ToString(RunClosedLoop(run, o).status)];
    } catch (const core::UserError& e) {
      if (std::regex_search(e.what(), located)) {
        ++outcomes["exit 2 naming the trace"];
      } else {
        failure = std::string("exit 2 without the trace's location: ") + e.what();
      }
    } catch (const std::exception& e) {
      failure = std::string("an internal failure (exit 1): ") + e.what();
    }
    if (!failure.empty()) {
      ++outcomes["failed"];
      ADD_FAILURE() << "trace mutant " << n << ": " << failure << "\n--- mutant ---\n" << text;
    }
  }
  EXPECT_EQ(PrintOutcomes(outcomes), mutants);
  EXPECT_GT(outcomes["exit 2 naming the trace"], mutants / 4);
  EXPECT_GT(outcomes["replays, run ends ok"], mutants / 20);  // and many mutants are still valid traces
}

}  // namespace
}  // namespace twin::engine
