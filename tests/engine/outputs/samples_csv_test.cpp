// samples.csv's writer (run_files.h): its rows, on the run's thread and on its own, and
// its write errors.
#include "engine/loop/closed_loop.h"

#include "control/controller.h"
#include "engine/loop/metrics.h"
#include "engine/outputs/run_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <streambuf>
#include <thread>
#include <vector>

#include "scene_test_util.h"

namespace twin::engine {
namespace {

using twin::testing::SourcePath;

// samples.csv's rows as printf's %.9g gives their numbers, written by the writer on the
// run's thread and on a thread of its own: over 10 001 samples (two blocks of 4 096
// rows and part of a third), with rows that lack a vector (x_used before the first
// measurement) and flags set (4m + 1 rejected)
std::string PrintfRows(const Scene& scene, const RunResult& r) {
  const Eigen::Index n = scene.design.plant.A.rows(), m = scene.design.plant.B.cols();
  std::string text;
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.9g", v);
    text += buf;
  };
  auto vec = [&](const Eigen::VectorXd& v, Eigen::Index size) {
    for (Eigen::Index i = 0; i < size; ++i) {
      text += ',';
      if (v.size() == size) num(v(i));
    }
  };
  for (const SampleRecord& s : r.samples) {
    text += std::to_string(s.k) + ',';
    num(s.t_s);
    vec(s.x_true, n), vec(s.x_measured, n), vec(s.x_used, n), vec(s.x_gain, n);
    text += ',' + std::to_string(s.used_k);
    vec(s.u, m);
    text += ',' + std::to_string(s.d) + ',';
    num(s.processing_s);
    text += ',';
    if (s.tau_sc_s >= 0) num(s.tau_sc_s);
    text += ',';
    if (s.tau_ca_s >= 0) num(s.tau_ca_s);
    for (bool f : {s.detected, s.sc_lost, s.sc_rejected, s.ca_lost, s.ca_rejected, s.beyond_N1})
      text += f ? ",1" : ",0";
    text += '\n';
  }
  return text;
}

TEST(SamplesCsv, RowsAreWhatPrintfGivesOnEitherThread) {
  const Scene scene = LoadScene(SourcePath("scenes/paper_section6.yaml"), {"simulation.duration_s=8000"});
  const RunResult r = RunClosedLoop(scene, {});
  ASSERT_EQ(r.samples.size(), 10001u);
  const std::string expected = PrintfRows(scene, r);
  int without_used = 0, rejected = 0;
  for (const SampleRecord& s : r.samples) without_used += s.x_used.size() == 0, rejected += s.sc_rejected;
  EXPECT_GT(without_used, 0);
  EXPECT_GT(rejected, 1000);
  for (const bool background : {false, true}) {
    std::ostringstream out;
    {
      SamplesCsvWriter writer(scene, out, background);
      for (const SampleRecord& s : r.samples) writer.Add(s);
      writer.Flush();
    }
    const std::string text = out.str();
    const size_t header = text.find('\n') + 1;
    EXPECT_EQ(text.substr(0, header).rfind("k,t_s,x1,x2,meas_x1,", 0), 0u);
    EXPECT_TRUE(text.compare(header, std::string::npos, expected) == 0) << "background " << background;
  }
}

// a write error on the writer's thread reaches Flush, which then writes nothing more (a
// stream that fails the writes of whole 1 MB blocks); a writer dropped before Flush
// stops its thread
TEST(SamplesCsv, TheThreadsWriteErrorReachesFlush) {
  struct BlockLost : std::exception {};
  struct FailingBlocks : std::streambuf {
    std::vector<std::thread::id> failed_on;  // the threads of the writes it failed
    int overflow(int c) override { return c; }
    std::streamsize xsputn(const char*, std::streamsize n) override {
      if (n < (1 << 20)) return n;
      failed_on.push_back(std::this_thread::get_id());
      throw BlockLost();  // the stream passes it on (badbit is in its exceptions)
    }
  };
  const Scene scene = LoadScene(SourcePath("scenes/paper_section6.yaml"), {"simulation.duration_s=20000"});
  const RunResult r = RunClosedLoop(scene, {});
  for (const bool background : {false, true}) {
    FailingBlocks failing;
    std::ostream out(&failing);
    out.exceptions(std::ios::badbit);
    SamplesCsvWriter writer(scene, out, background);
    bool added = false;
    EXPECT_THROW(
        {
          for (const SampleRecord& s : r.samples) writer.Add(s);
          added = true;
          writer.Flush();
        },
        BlockLost)
        << "background " << background;
    // on the run's thread the block's write throws in Add; on the writer's own, in Flush
    EXPECT_EQ(added, background);
    ASSERT_EQ(failing.failed_on.size(), 1u) << "background " << background;
    EXPECT_EQ(failing.failed_on[0] == std::this_thread::get_id(), !background);
  }
  std::ostringstream out;
  SamplesCsvWriter dropped(scene, out, true);
  for (const SampleRecord& s : r.samples) dropped.Add(s);
}


}  // namespace
}  // namespace twin::engine
