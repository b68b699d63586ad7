// The module libtwin_video.so (video_codec.h): H.264 in MP4 written with FFmpeg's
// libavcodec and libavformat (libx264 at CRF 23 and a preset, "veryfast" unless asked), MJPG in AVI
// with cv::VideoWriter, and every video read with cv::VideoCapture, on OpenCV's FFmpeg
// backend. The only code of the project that includes OpenCV's videoio or FFmpeg.
//
// Why not cv::VideoWriter for H.264 as well: it gives libx264 its default preset
// (medium) and has no way to choose another, and medium's trellis quantization on the
// sensor's noisy frames took much of a run's wall time with a video. CRF 23 is what
// OpenCV asks for; the preset changes how hard the encoder searches, not the quality
// it aims at.
//
// Threads: libx264 frame-threads, and the thread count changes the stream (each frame
// thread searches motion only in the rows its reference has coded so far). Left to
// itself libx264 takes 1.5 threads a CPU of the process's affinity, so the same run
// gave other bytes pinned to one CPU than on two. The count is fixed at 3, libx264's own
// choice for 2 CPUs, so a run writes the same file on any machine.
//
// No B-frames, whatever the preset: the sensor's temporal noise (EMVA 1288 shot and dark
// noise, fresh in every frame) leaves B-frames little to predict, and choosing and
// coding them was a quarter of the encoder's work. On the 30 s bench_nipvss video with
// its panel at veryfast, B-frames took the file from 403 to 348 kb/s (−14 %) at the same
// quality (x264's own PSNR of Y 41.92 against 41.86 dB, SSIM 0.9837 against 0.9833)
// and the run 1.35× as long. Without them frames are also coded in their order.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/outputs/video_codec.h"

namespace twin::engine {
namespace {

constexpr const char* kH264Crf = "23";
constexpr int kH264Threads = 3;

class H264Encoder final : public VideoEncoder {
 public:
  ~H264Encoder() override { Free(); }
  // false when FFmpeg has no H.264 encoder, the size is odd or the file cannot be made
  bool Open(const std::string& file, double fps, const cv::Size& size, const std::string& preset);
  void Write(const cv::Mat& bgr) override;
  void Close() override;

 private:
  void Send(const AVFrame* frame);  // null: the end of the stream
  void Free();

  AVFormatContext* format_ = nullptr;
  AVCodecContext* codec_ = nullptr;
  AVStream* stream_ = nullptr;
  AVFrame* frame_ = nullptr;
  AVPacket* packet_ = nullptr;
  std::int64_t next_pts_ = 0;
  bool open_ = false;
  cv::Mat i420_;
};

bool H264Encoder::Open(const std::string& file, double fps, const cv::Size& size, const std::string& preset) {
  if (size.width % 2 || size.height % 2 || !(fps > 0)) return false;  // 4:2:0 chroma
  av_log_set_level(AV_LOG_ERROR);                                     // not libx264's banner, as OpenCV's backend does
  const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!codec || avformat_alloc_output_context2(&format_, nullptr, "mp4", file.c_str()) < 0) return false;
  stream_ = avformat_new_stream(format_, nullptr);
  codec_ = avcodec_alloc_context3(codec);
  frame_ = av_frame_alloc();
  packet_ = av_packet_alloc();
  if (!stream_ || !codec_ || !frame_ || !packet_) return false;
  codec_->width = size.width;
  codec_->height = size.height;
  codec_->pix_fmt = AV_PIX_FMT_YUV420P;
  codec_->framerate = av_d2q(fps, 1 << 20);
  codec_->time_base = av_inv_q(codec_->framerate);
  // cv::cvtColor's BGR → I420 is BT.601 with Y in 16..235
  codec_->color_range = AVCOL_RANGE_MPEG;
  codec_->colorspace = AVCOL_SPC_SMPTE170M;
  codec_->color_primaries = AVCOL_PRI_SMPTE170M;
  codec_->color_trc = AVCOL_TRC_SMPTE170M;
  if (format_->oformat->flags & AVFMT_GLOBALHEADER) codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (av_opt_set(codec_->priv_data, "preset", preset.c_str(), 0) < 0) return false;
  av_opt_set(codec_->priv_data, "crf", kH264Crf, 0);
  codec_->max_b_frames = 0;  // libx264's bframes, over the preset's
  codec_->thread_count = kH264Threads;
  if (avcodec_open2(codec_, codec, nullptr) < 0) return false;
  if (avcodec_parameters_from_context(stream_->codecpar, codec_) < 0) return false;
  stream_->time_base = codec_->time_base;
  stream_->avg_frame_rate = codec_->framerate;
  if (avio_open(&format_->pb, file.c_str(), AVIO_FLAG_WRITE) < 0) return false;
  if (avformat_write_header(format_, nullptr) < 0) return false;
  frame_->format = codec_->pix_fmt;
  frame_->width = size.width;
  frame_->height = size.height;
  if (av_frame_get_buffer(frame_, 0) < 0) return false;
  open_ = true;
  return true;
}

void H264Encoder::Write(const cv::Mat& bgr) {
  if (!open_ || bgr.cols != codec_->width || bgr.rows != codec_->height || bgr.type() != CV_8UC3) return;
  cv::cvtColor(bgr, i420_, cv::COLOR_BGR2YUV_I420);  // Y rows, then U, then V at half size
  if (av_frame_make_writable(frame_) < 0) return;
  const int w = codec_->width, h = codec_->height;
  const std::uint8_t* src = i420_.ptr<std::uint8_t>();
  for (int plane = 0; plane < 3; ++plane) {
    const int pw = plane ? w / 2 : w, ph = plane ? h / 2 : h;
    for (int r = 0; r < ph; ++r, src += pw) std::memcpy(frame_->data[plane] + r * frame_->linesize[plane], src, pw);
  }
  frame_->pts = next_pts_++;
  Send(frame_);
}

void H264Encoder::Send(const AVFrame* frame) {
  if (avcodec_send_frame(codec_, frame) < 0) return;
  while (avcodec_receive_packet(codec_, packet_) == 0) {
    av_packet_rescale_ts(packet_, codec_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    av_interleaved_write_frame(format_, packet_);  // takes the packet's data
  }
}

void H264Encoder::Close() {
  if (!open_) return;
  Send(nullptr);
  av_write_trailer(format_);
  open_ = false;
  Free();
}

void H264Encoder::Free() {
  if (format_ && format_->pb) avio_closep(&format_->pb);
  avformat_free_context(format_);
  format_ = nullptr;
  avcodec_free_context(&codec_);
  av_frame_free(&frame_);
  av_packet_free(&packet_);
}

class OpenCvEncoder final : public VideoEncoder {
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
                                                               double fps, const cv::Size& size,
                                                               const std::string& h264_preset) {
  try {
    if (fourcc == "avc1") {
      auto e = std::make_unique<twin::engine::H264Encoder>();
      return e->Open(file, fps, size, h264_preset) ? e.release() : nullptr;
    }
    if (fourcc.size() != 4) return nullptr;
    auto e = std::make_unique<twin::engine::OpenCvEncoder>();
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
