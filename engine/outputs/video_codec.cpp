#include "engine/outputs/video_codec.h"

#include "engine/core/module.h"

namespace twin::engine {

std::unique_ptr<VideoEncoder> OpenVideoEncoder(const std::string& file, const std::string& fourcc, double fps,
                                               const cv::Size& size, const std::string& h264_preset) {
  static OpenVideoEncoderFn* const open =
      core::ModuleFunction<OpenVideoEncoderFn>(kVideoModule, "twin_open_video_encoder");
  return std::unique_ptr<VideoEncoder>(open(file, fourcc, fps, size, h264_preset));
}

std::unique_ptr<VideoDecoder> OpenVideoDecoder(const std::string& file) {
  static OpenVideoDecoderFn* const open =
      core::ModuleFunction<OpenVideoDecoderFn>(kVideoModule, "twin_open_video_decoder");
  return std::unique_ptr<VideoDecoder>(open(file));
}

}  // namespace twin::engine
