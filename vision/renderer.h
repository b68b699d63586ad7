// Off-screen rendering of the bench with OSMesa (software GL; no display, no EGL).
// The only code of the project that includes GL. Draws the bench in 3D with a depth
// buffer: the wall (z = −0.2 m) and the table's front, the rail and its end stops
// behind the cart, the cart as a box whose front face is the plane z = 0, the rod as a
// cylinder in front of it (its axis in the plane z = r) and the pivot's cap, lit by the
// scene's lamp and ambient light with Lambertian (diffuse) reflection (sensor_model.h:
// LightConfig), per vertex on finely divided surfaces. The output is the radiance
// factor I in [0, 1]. The camera's intrinsics and pose set the projection, and a
// sub-pixel jitter shifts it (sub-frames with different jitter antialias edges).
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <stdexcept>
#include <vector>

#include "vision/bench_pose.h"
#include "vision/camera_model.h"

namespace twin::vision {

class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error(what) {}
};

// The pinhole image a render fills: its size and intrinsics (pixel centres at integer
// u, v). A camera with distortion renders a wider field, then remaps (camera_sensor.h).
struct RenderView {
  int width_px = CameraConfig::kWidthPx, height_px = CameraConfig::kHeightPx;
  double fx_px = 0, cx_px = 0, cy_px = 0;
  static RenderView Native(const CameraConfig& c) {
    return {CameraConfig::kWidthPx, CameraConfig::kHeightPx, c.fx_px(), c.cx_px(), c.cy_px()};
  }
};

// the calibration target (engine/core/bench_bodies.h)
using core::CheckerboardTarget;

// A reflectance map: an image read as 8-bit grey (g / 255 = reflectance). Throws
// RenderError when the file cannot be read.
cv::Mat ReadReflectanceImage(const std::string& file);

class Renderer {
 public:
  // Throws RenderError when no OSMesa context can be created.
  Renderer(const CameraConfig& camera, const BenchBodies& geometry, const LightConfig& light = {});
  Renderer(const CameraConfig& camera, const BenchBodies& geometry, const RenderView& view,
           const LightConfig& light = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders one view; returns intensities in [0, 1], row-major, top row first.
  const std::vector<float>& Render(const BenchPose& pose, double jitter_u_px = 0.0, double jitter_v_px = 0.0);
  // the board alone before a uniform grey background, lit by the scene's lamp, at the
  // pose p_C = R p_B + t in OpenCV's camera frame (x right, y down, z forward)
  const std::vector<float>& RenderBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB, const cv::Vec3d& t_CB,
                                        double jitter_u_px = 0.0, double jitter_v_px = 0.0);
  const RenderView& view() const { return view_; }

  // The bench in two parts (Render is both): the static bodies' image for a jitter,
  // drawn once and kept, and the box the moving bodies cover, redrawn each time.
  // pixels [col0, col1] × [row0, row1] of the render, row 0 at the top
  struct PixelBox {
    int col0 = 0, row0 = 0, col1 = 0, row1 = 0;
  };
  const std::vector<float>& StaticLayer(double jitter_u_px, double jitter_v_px);
  PixelBox MovingBox(const BenchPose& pose, double jitter_u_px, double jitter_v_px) const;
  // the image inside `box` (which must hold MovingBox's); outside it the result holds
  // whatever an earlier render left there
  const std::vector<float>& RenderMoving(const BenchPose& pose, double jitter_u_px, double jitter_v_px,
                                         const PixelBox& box);

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
  // the static bodies' image for one jitter (the camera's sub-frames use a fixed set)
  struct Layer {
    double jitter_u_px = 0, jitter_v_px = 0;
    std::vector<float> gray;
  };
  static constexpr size_t kMaxLayers = 64;
  void Begin(double jitter_u_px, double jitter_v_px, float background, float alpha = 1.0f,
             const PixelBox* box = nullptr);
  void DrawWallAndTable();
  void DrawRailAndStops();
  void DrawMoving(const BenchPose& pose);

  void LoadView();
  void SetUpLighting();
  const std::vector<float>& Finish();
  CameraConfig camera_;
  RenderView view_;
  LightConfig light_;
  CameraPose pose_;
  BenchBodies geometry_;
  std::vector<std::uint8_t> rgba_;
  std::vector<float> gray_;
  std::vector<Layer> layers_;
};

}  // namespace twin::vision
