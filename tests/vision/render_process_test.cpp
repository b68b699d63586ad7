// RenderProcess: a copy of a renderer in a process of its own draws the renderer's bits,
// and a copy that ended is an error, not a hang.
#include "vision/render/render_process.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace twin::vision {
namespace {

std::vector<RenderProcess::Job> Jobs(const Renderer& r, const std::vector<rig::Pose>& poses) {
  std::vector<RenderProcess::Job> jobs;
  for (size_t i = 0; i < poses.size(); ++i) {
    const double ju = 0.25 * static_cast<double>(i) - 0.375, jv = 0.125 - 0.25 * static_cast<double>(i);
    jobs.push_back({poses[i], ju, jv, r.MovingBox(poses[i], ju, jv)});
  }
  return jobs;
}

size_t BoxPixels(const Renderer::PixelBox& b) {
  return static_cast<size_t>(b.col1 - b.col0 + 1) * static_cast<size_t>(b.row1 - b.row0 + 1);
}

// each job's box in the copy's slot j against the renderer's own drawing of it
void ExpectTheRenderersBits(Renderer& renderer, const RenderProcess& copy,
                            const std::vector<RenderProcess::Job>& jobs) {
  for (size_t j = 0; j < jobs.size(); ++j) {
    const RenderProcess::Job& job = jobs[j];
    std::vector<float> own(BoxPixels(job.box));
    renderer.ComposeMoving(job.pose, job.jitter_u_px, job.jitter_v_px, job.box, own.data(),
                           static_cast<size_t>(job.box.col1 - job.box.col0 + 1));
    ASSERT_GT(own.size(), 100u);
    EXPECT_EQ(std::memcmp(own.data(), copy.Output(j), own.size() * sizeof(float)), 0) << "job " << j;
  }
}

// the copy's boxes, for poses before and after it was made and for jitters whose static
// layers the renderer had not drawn when it was made, against the renderer's own
TEST(RenderProcess, TheCopyDrawsTheRenderersBits) {
  CameraConfig cam;
  Renderer renderer(cam, rig::Bodies{});
  renderer.Render({0.05, 0.1}, 0.125, 0.375);
  RenderProcess copy(renderer, 3);
  for (const std::vector<rig::Pose>& poses : {std::vector<rig::Pose>{{0.05, 0.1}, {-0.1, 0.3}},
                                              std::vector<rig::Pose>{{0.2, -0.4}, {0.0, 0.0}, {0.3, 1.2}}}) {
    const std::vector<RenderProcess::Job> jobs = Jobs(renderer, poses);
    copy.Start(jobs);
    copy.Wait();
    ExpectTheRenderersBits(renderer, copy, jobs);
  }
  EXPECT_THROW(copy.Start(Jobs(renderer, {{0, 0}, {0, 0}, {0, 0}, {0, 0}})), RenderError);  // more than made for
}

// requests queue: two started before a Wait are both drawn, each job into its slot
// (the first request's into 0 and 1, the second's from 2), a Wait for one request
// waits for it and those before, and a job beyond the slots made is refused
TEST(RenderProcess, QueuedRequestsFillTheirOwnSlots) {
  CameraConfig cam;
  Renderer renderer(cam, rig::Bodies{});
  renderer.Render({0.0, 0.0}, 0.0, 0.0);
  RenderProcess copy(renderer, 4);
  const std::vector<RenderProcess::Job> jobs = Jobs(renderer, {{0.05, 0.1}, {-0.1, 0.3}, {0.2, -0.4}, {0.1, 0.2}});
  copy.Start({jobs[0], jobs[1]}, 0);
  copy.Start({jobs[2], jobs[3]}, 2);
  copy.Wait();
  ExpectTheRenderersBits(renderer, copy, jobs);
  // waiting for the first of two requests: its slots are drawn, the second's go on
  const RenderProcess::Ticket first = copy.Start({jobs[1], jobs[0]}, 0);
  const RenderProcess::Ticket second = copy.Start({jobs[3], jobs[2]}, 2);
  EXPECT_EQ(second, first + 1);
  copy.Wait(first);
  ExpectTheRenderersBits(renderer, copy, {jobs[1], jobs[0]});
  copy.Wait(second);
  ExpectTheRenderersBits(renderer, copy, {jobs[1], jobs[0], jobs[3], jobs[2]});
  copy.Wait(first);                                  // answered already: returns at once
  EXPECT_THROW(copy.Wait(second + 1), RenderError);  // no such request yet
  EXPECT_THROW(copy.Start({jobs[0]}, 4), RenderError);
  copy.Wait();  // nothing was started: returns at once
}

// more requests started before a Wait than the shared ring holds (4): the oldest
// replies are read to make room, and every box still lands in its slot. Then requests
// that find the copy asleep (started long after its last reply) and a Wait that
// sleeps until the copy is done
TEST(RenderProcess, ManyQueuedRequestsAndRequestsToASleepingCopy) {
  CameraConfig cam;
  Renderer renderer(cam, rig::Bodies{});
  renderer.Render({0.0, 0.0}, 0.0, 0.0);
  RenderProcess copy(renderer, 7);
  const std::vector<RenderProcess::Job> jobs =
      Jobs(renderer, {{0.05, 0.1}, {-0.1, 0.3}, {0.2, -0.4}, {0.1, 0.2}, {-0.3, -0.1}, {0.0, 0.5}, {0.25, 0.05}});
  for (size_t j = 0; j < jobs.size(); ++j) copy.Start({jobs[j]}, j);
  copy.Wait();
  ExpectTheRenderersBits(renderer, copy, jobs);
  for (int round = 0; round < 3; ++round) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    copy.Start({jobs[0], jobs[1], jobs[2]}, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    copy.Start({jobs[3]}, 3);
    copy.Wait();
    ExpectTheRenderersBits(renderer, copy, {jobs[0], jobs[1], jobs[2], jobs[3]});
  }
}

TEST(RenderProcess, ACopyThatEndedIsAnError) {
  Renderer renderer(CameraConfig{}, rig::Bodies{});
  RenderProcess copy(renderer, 1);
  ASSERT_EQ(::kill(copy.pid(), SIGKILL), 0);
  EXPECT_THROW(
      {
        copy.Start(Jobs(renderer, {{0.0, 0.1}}));
        copy.Wait();
      },
      RenderError);
  EXPECT_THROW(copy.Start(Jobs(renderer, {{0.0, 0.1}})), RenderError);  // and stays one
  // ended while the caller waits for its reply
  RenderProcess other(renderer, 1);
  other.Start(Jobs(renderer, {{0.0, 0.1}}));
  other.Wait();
  ASSERT_EQ(::kill(other.pid(), SIGSTOP), 0);  // the request below is never served
  other.Start(Jobs(renderer, {{0.1, 0.2}}));
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::kill(other.pid(), SIGKILL);
  });
  EXPECT_THROW(other.Wait(), RenderError);
  killer.join();
}

TEST(RenderProcess, RefusesWhatItCannotCopy) {
  Renderer renderer(CameraConfig{}, rig::Bodies{});
  EXPECT_THROW(RenderProcess(renderer, 0), RenderError);
  EXPECT_THROW(RenderProcess(renderer, RenderProcess::kMaxJobs + 1), RenderError);
  // llvmpipe's own rasterizer threads would not be in the copy
  const std::string before = std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "";
  ::setenv("LP_NUM_THREADS", "2", 1);
  EXPECT_THROW(RenderProcess(renderer, 1), RenderError);
  ::setenv("LP_NUM_THREADS", before.c_str(), 1);
}

}  // namespace
}  // namespace twin::vision
