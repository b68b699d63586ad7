// Drawing on camera frames for people: the detected rod and cart, true against
// estimated angle, and the timing of the sample (t, τsc, τca, d, u).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "engine/loop/closed_loop.h"

namespace twin::engine {

// A BGR copy of the frame with the detection and a text block. `status` is printed
// when not empty (the run's end).
cv::Mat DrawOverlay(const FrameView& frame, const std::string& label, const std::string& status = "");

}  // namespace twin::engine
