// Off-screen rendering of the bench with OSMesa (software GL; no display, no EGL).
// The only code of the project that includes GL. Draws, back to front, a wall with a
// light gradient, the rail with its end stops, the cart, the pendulum rod and the
// pivot, from a BenchPose (the moving parts in the plane z = 0, in painter's order); the camera's intrinsics and pose
// set the projection, and a sub-pixel jitter shifts it (sub-frames with different jitter antialias edges). Cost: ~1 ms
// a frame at 659×494 on llvmpipe (see the README for measurements).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "vision/bench_pose.h"
#include "vision/camera_model.h"

namespace twin::vision {

class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error(what) {}
};

class Renderer {
 public:
  // Throws RenderError when no OSMesa context can be created.
  Renderer(const CameraConfig& camera, const BenchGeometry& geometry);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders one view; returns intensities in [0, 1], row-major, top row first.
  const std::vector<float>& Render(const BenchPose& pose, double jitter_u_px = 0.0, double jitter_v_px = 0.0);

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
  CameraConfig camera_;
  CameraPose pose_;
  BenchGeometry geometry_;
  std::vector<std::uint8_t> rgba_;
  std::vector<float> gray_;
};

}  // namespace twin::vision
