// Video encoding and decoding with FFmpeg (H.264 through libavcodec, MJPG and reading
// through OpenCV's FFmpeg backend), in the module libtwin_video.so (video_ffmpeg.cpp),
// which is opened when a command first writes or reads a video (engine/core/module.h):
// OpenCV's video I/O brings some 240 libraries that a command without video need not
// load.
#pragma once

#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>

namespace twin::engine {

class VideoEncoder {
 public:
  virtual ~VideoEncoder() = default;
  virtual void Write(const cv::Mat& bgr) = 0;
  virtual void Close() = 0;
};

class VideoDecoder {
 public:
  virtual ~VideoDecoder() = default;
  // the next frame; false at the end
  virtual bool Read(cv::Mat& bgr) = 0;
  virtual double fps() const = 0;
};

// libx264's presets, fastest first: how hard the encoder searches at the same CRF (the
// same quality aimed at), so the file's size against the time to write it
inline constexpr const char* kH264Presets[] = {"ultrafast", "superfast", "veryfast", "faster",  "fast",
                                               "medium",    "slow",      "slower",   "veryslow"};
inline constexpr const char* kDefaultH264Preset = "veryfast";

// A colour video at `file` with the four-character code `fourcc` ("avc1" for H.264 at
// `h264_preset`, "MJPG"); null when the backend cannot open it. Throws
// core::ModuleError when the module is not installed.
std::unique_ptr<VideoEncoder> OpenVideoEncoder(const std::string& file, const std::string& fourcc, double fps,
                                               const cv::Size& size,
                                               const std::string& h264_preset = kDefaultH264Preset);
// null when the file cannot be opened
std::unique_ptr<VideoDecoder> OpenVideoDecoder(const std::string& file);

// the module's entry points (null when the file cannot be opened)
using OpenVideoEncoderFn = VideoEncoder*(const std::string& file, const std::string& fourcc, double fps,
                                         const cv::Size& size, const std::string& h264_preset);
using OpenVideoDecoderFn = VideoDecoder*(const std::string& file);
inline constexpr const char* kVideoModule = "libtwin_video.so";

}  // namespace twin::engine
