// The video outputs below the command line: the H.264 codec module, the strip chart of
// the video's panel and the writer's thread.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

#include "engine/outputs/video_codec.h"
#include "engine/outputs/video_writer.h"
#include "scene_test_util.h"

namespace twin {
namespace {

// H.264 through FFmpeg: the frames come back with the colours written (BT.601 with Y in
// 16..235 both ways), one per frame written, at the frame rate given
TEST(VideoCodec, H264FramesDecodeToTheColoursWritten) {
  testing::TempDir dir;
  const std::string file = (dir.path() / "colours.mp4").string();
  const cv::Size size(660, 494);
  const std::vector<cv::Scalar> patches = {{0, 0, 0},   {255, 255, 255}, {128, 128, 128}, {0, 0, 255},
                                           {0, 255, 0}, {255, 0, 0},     {40, 200, 220},  {25, 25, 25}};
  std::vector<cv::Mat> written;
  for (int k = 0; k < 20; ++k) {
    cv::Mat f(size, CV_8UC3, cv::Scalar(90, 90, 90));
    for (size_t i = 0; i < patches.size(); ++i)
      cv::rectangle(f, cv::Rect(20 + 80 * static_cast<int>(i) + k, 100, 60, 200), patches[i], cv::FILLED);
    written.push_back(f);
  }
  {
    std::unique_ptr<engine::VideoEncoder> encoder = engine::OpenVideoEncoder(file, "avc1", 50.0, size);
    ASSERT_TRUE(encoder);
    for (const cv::Mat& f : written) encoder->Write(f);
    encoder->Close();
  }
  std::unique_ptr<engine::VideoDecoder> decoder = engine::OpenVideoDecoder(file);
  ASSERT_TRUE(decoder);
  EXPECT_NEAR(decoder->fps(), 50.0, 1e-6);
  cv::Mat img;
  size_t k = 0;
  for (; decoder->Read(img); ++k) {
    ASSERT_LT(k, written.size());
    ASSERT_EQ(img.size(), size);
    for (size_t i = 0; i < patches.size(); ++i) {
      // inside the patch, clear of its edges' chroma
      const cv::Rect inside(28 + 80 * static_cast<int>(i) + static_cast<int>(k), 110, 44, 180);
      const cv::Scalar mean = cv::mean(img(inside));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c], patches[i][c], 6.0) << "frame " << k << " patch " << i;
    }
    EXPECT_LT(cv::norm(img, written[k], cv::NORM_L1) / static_cast<double>(img.total() * 3), 3.0) << k;
  }
  EXPECT_EQ(k, written.size());
  // a size H.264's 4:2:0 chroma cannot take is refused, not written wrong
  EXPECT_FALSE(engine::OpenVideoEncoder((dir.path() / "odd.mp4").string(), "avc1", 50.0, cv::Size(659, 494)));
}

// A strip chart draws each sample onto the kept chart: with one trace that is the chart
// drawn afresh, bit for bit; it is drawn afresh only when a value leaves the range (a
// few times for a bounded trace) or time passes the axis's end (which then doubles).
TEST(StripChart, DrawsEachSampleOntoTheKeptChartAndAfreshOnlyWhenAnAxisChanges) {
  engine::StripChart chart(cv::Size(339, 222), "x", {cv::Scalar(80, 200, 255)}, 30.0);
  const int first = chart.redraws();
  for (int k = 0; k < 1500; ++k) {
    const double t = 0.02 * k;
    chart.Add(t, {0.05 * std::exp(-t / 3) * std::cos(9 * t) + 0.01 * std::sin(2 * t)});
  }
  EXPECT_LE(chart.redraws() - first, 12);
  EXPECT_GE(chart.redraws() - first, 1);  // the first sample's range
  EXPECT_EQ(chart.t_end_s(), 30.0);
  cv::Mat kept(240, 360, CV_8UC3, cv::Scalar(0, 0, 0)), afresh = kept.clone();
  chart.DrawInto(kept, {10, 10});
  chart.Redraw();
  chart.DrawInto(afresh, {10, 10});
  EXPECT_EQ(cv::norm(kept, afresh, cv::NORM_INF), 0.0);
  std::vector<cv::Mat> bgr;
  cv::split(kept, bgr);
  EXPECT_GT(cv::countNonZero((bgr[0] < 120) & (bgr[2] > 150)), 300);  // the trace's orange, not the title's grey
  // a value beyond the range, and a time beyond the axis's end
  const int before = chart.redraws();
  chart.Add(30.0, {1.0});
  EXPECT_EQ(chart.redraws(), before + 1);
  chart.Add(100.0, {0.0});
  EXPECT_EQ(chart.t_end_s(), 120.0);
  EXPECT_EQ(chart.redraws(), before + 2);
  // a value that is not a number leaves the range and the other traces alone
  engine::StripChart two(cv::Size(100, 50), "z", {cv::Scalar(255, 255, 255), cv::Scalar(0, 0, 255)}, 1.0);
  two.Add(0.1, {0.5, 0.2});
  const int redrawn = two.redraws();
  two.Add(0.2, {std::nan(""), 0.3});
  two.Add(0.3, {std::numeric_limits<double>::infinity(), 0.25});
  EXPECT_EQ(two.redraws(), redrawn);
  two.Add(0.4, {0.5, 2.0});  // a new range, of the numbers alone (and ±1e-3, which it always holds)
  EXPECT_EQ(two.redraws(), redrawn + 1);
  EXPECT_NEAR(two.range().first, -1e-3 - 0.2001, 1e-12);
  EXPECT_NEAR(two.range().second, 2.0 + 0.2001, 1e-12);
  // without a duration the axis starts at 1 s and doubles
  engine::StripChart open_ended(cv::Size(100, 50), "y", {cv::Scalar(255, 255, 255)}, 0.0);
  EXPECT_EQ(open_ended.t_end_s(), 1.0);
  open_ended.Add(5.0, {0.0});
  EXPECT_EQ(open_ended.t_end_s(), 8.0);
  // a sample with another number of values than traces is the caller's error
  EXPECT_THROW(two.Add(0.5, {1.0}), std::invalid_argument);
  EXPECT_THROW(open_ended.Add(6.0, {0.0, 1.0}), std::invalid_argument);
}

// Frames are drawn and encoded on the writer's thread while more are added: each one in
// its turn (more are added than its queue holds), the last with the run's status, and
// an abandoned video leaves no file
TEST(VideoWriterThread, FramesComeOutInTheOrderAddedAndTheLastWithTheStatus) {
  testing::TempDir dir;
  constexpr int kFrames = 30;
  engine::VideoOptions o;
  o.path = (dir.path() / "order.mp4").string();
  o.mjpg = true;
  o.label = "order";
  std::vector<cv::Mat> images;
  for (int k = 0; k < kFrames; ++k) images.emplace_back(494, 659, CV_8UC1, cv::Scalar(8 * k));
  const std::optional<vision::Detection> none;
  std::string written;
  {
    engine::VideoWriter writer(o, 0.02);
    for (int k = 0; k < kFrames; ++k) {
      engine::FrameView v;
      v.k = k;
      v.t_s = 0.02 * k;
      v.image = &images[static_cast<size_t>(k)];
      v.detection = &none;
      writer.Add(v);
    }
    written = writer.Finish("status: fell");
  }
  EXPECT_EQ(written, (dir.path() / "order.avi").string());
  cv::VideoCapture cap(written, cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  cv::Mat img;
  int k = 0;
  for (; cap.read(img); ++k) {
    ASSERT_LT(k, kFrames);
    // below the overlay's text, left of the status line
    EXPECT_NEAR(cv::mean(img(cv::Rect(20, 400, 200, 80)))[0], 8.0 * k, 3.0) << "frame " << k;
    const cv::Mat centre = img(cv::Rect(659 / 2 - 120, 494 / 2 - 30, 240, 40));
    std::vector<cv::Mat> bgr;
    cv::split(centre, bgr);
    const int red = cv::countNonZero(bgr[2] > bgr[1] + 100);
    if (k == kFrames - 1) {
      EXPECT_GT(red, 200) << "the status is drawn on the last frame";
    } else {
      EXPECT_EQ(red, 0) << "frame " << k;
    }
  }
  EXPECT_EQ(k, kFrames);
  // abandoned with frames still queued: no file under either name
  engine::VideoOptions a = o;
  a.path = (dir.path() / "abandoned.mp4").string();
  engine::VideoWriter writer(a, 0.02);
  for (int j = 0; j < kFrames; ++j) {
    engine::FrameView v;
    v.image = &images[static_cast<size_t>(j)];
    v.detection = &none;
    writer.Add(v);
  }
  writer.Abandon();
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "abandoned.avi"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "abandoned.partial.avi"));
}

}  // namespace
}  // namespace twin
