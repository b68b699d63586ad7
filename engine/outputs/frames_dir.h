// A labelled image set from a run (`twin run --frames DIR`): every camera frame as the
// sensor gave it (mono8 PNG, no overlay) in DIR/frames/K.png, and DIR/frames.csv with
// the truth of each:
//
//   k, t_s, file, alpha_m, theta_rad        the pose at the trigger s_k
//   mid_alpha_m, mid_theta_rad              the pose at mid-exposure (FrameView)
//   detected, est_alpha_m, est_theta_rad    the estimator's detection (empty without)
//   file_y12                                 with the 12-bit codes: their 16-bit PNG
//                                            (frames/K_y12.png, values 0..4095)
//
// Numbers are written in their shortest form that reads back exactly.
#pragma once

#include <memory>
#include <string>

#include "engine/loop/closed_loop.h"
#include "engine/outputs/atomic_file.h"

namespace twin::engine {

class FramesWriter {
 public:
  // `dir` exists (an OutputDir owning "frames" and "frames.csv"); makes DIR/frames;
  // `y12`: the frames come with their 12-bit codes (RunOptions::frames_y12)
  FramesWriter(const std::string& dir, bool y12);
  void Add(const FrameView& f);
  void Commit();  // frames.csv appears; the PNGs are written as they come
  std::int64_t count() const { return count_; }

 private:
  std::string dir_;
  std::unique_ptr<AtomicFile> csv_;
  bool y12_;
  std::int64_t count_ = 0;
};

}  // namespace twin::engine
