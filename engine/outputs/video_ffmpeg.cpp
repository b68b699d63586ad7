// The module libtwin_video.so (video_codec.h): cv::VideoWriter and cv::VideoCapture on
// OpenCV's FFmpeg backend. The only code of the project that includes OpenCV's videoio.
#include <exception>
#include <memory>
#include <opencv2/videoio.hpp>

#include "engine/outputs/video_codec.h"

namespace twin::engine {
namespace {

class FfmpegEncoder final : public VideoEncoder {
 public:
  void Write(const cv::Mat& bgr) override { writer.write(bgr); }
  void Close() override { writer.release(); }
  cv::VideoWriter writer;
};

class FfmpegDecoder final : public VideoDecoder {
 public:
  bool Read(cv::Mat& bgr) override { return capture.read(bgr); }
  double fps() const override { return capture.get(cv::CAP_PROP_FPS); }
  cv::VideoCapture capture;
};

}  // namespace
}  // namespace twin::engine

extern "C" twin::engine::VideoEncoder* twin_open_video_encoder(const std::string& file, const std::string& fourcc,
                                                               double fps, const cv::Size& size) {
  try {
    if (fourcc.size() != 4) return nullptr;
    auto e = std::make_unique<twin::engine::FfmpegEncoder>();
    const int code = cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]);
    if (!e->writer.open(file, cv::CAP_FFMPEG, code, fps, size, true) || !e->writer.isOpened()) return nullptr;
    return e.release();
  } catch (const std::exception&) {
    return nullptr;
  }
}

extern "C" twin::engine::VideoDecoder* twin_open_video_decoder(const std::string& file) {
  try {
    auto d = std::make_unique<twin::engine::FfmpegDecoder>();
    if (!d->capture.open(file, cv::CAP_FFMPEG) || !d->capture.isOpened()) return nullptr;
    return d.release();
  } catch (const std::exception&) {
    return nullptr;
  }
}
