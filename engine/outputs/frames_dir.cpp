#include "engine/outputs/frames_dir.h"

#include <charconv>
#include <cstdio>
#include <filesystem>

#include "vision/render/png_file.h"

namespace twin::engine {
namespace {

std::string Shortest(double v) {
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

FramesWriter::FramesWriter(const std::string& dir, bool y12) : dir_(dir), y12_(y12) {
  std::error_code ec;
  std::filesystem::create_directories(dir_ + "/frames", ec);
  if (ec) throw OutputError(dir_ + "/frames: cannot be created: " + ec.message());
  csv_ = std::make_unique<AtomicFile>(dir_ + "/frames.csv");
  csv_->stream() << "k,t_s,file,alpha_m,theta_rad,mid_alpha_m,mid_theta_rad,detected,est_alpha_m,est_theta_rad"
                 << (y12_ ? ",file_y12\n" : "\n");
}

void FramesWriter::Add(const FrameView& f) {
  char name[40];
  std::snprintf(name, sizeof name, "frames/%06lld.png", static_cast<long long>(f.k));
  const std::vector<unsigned char> png = vision::EncodePng(*f.image);
  WriteFileAtomically(dir_ + "/" + name, std::string(png.begin(), png.end()));
  char name12[48] = "";
  if (y12_ && f.y12) {
    std::snprintf(name12, sizeof name12, "frames/%06lld_y12.png", static_cast<long long>(f.k));
    const std::vector<unsigned char> png12 = vision::EncodePng(*f.y12);
    WriteFileAtomically(dir_ + "/" + name12, std::string(png12.begin(), png12.end()));
  }
  const std::optional<vision::Detection>& d = *f.detection;
  csv_->stream() << f.k << ',' << Shortest(f.t_s) << ',' << name << ',' << Shortest(f.true_pose.cart_position_m) << ','
                 << Shortest(f.true_pose.pendulum_angle_rad) << ',' << Shortest(f.mid_exposure_pose.cart_position_m)
                 << ',' << Shortest(f.mid_exposure_pose.pendulum_angle_rad) << ',' << (d ? 1 : 0) << ','
                 << (d ? Shortest(d->alpha_m) : "") << ',' << (d ? Shortest(d->theta_rad) : "");
  if (y12_) csv_->stream() << ',' << name12;
  csv_->stream() << '\n';
  ++count_;
}

void FramesWriter::Commit() { csv_->Commit(); }

}  // namespace twin::engine
