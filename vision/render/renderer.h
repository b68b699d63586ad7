// Off-screen rendering of the bench: the intensities a render sees, drawn by the OSMesa
// module (gl_scene.h, renderer_gl.cpp: the 3D bodies, the lamp and ambient light with
// Lambertian reflection), which is opened on the first Renderer made. The output is
// the radiance factor I in [0, 1]. The camera's intrinsics and pose set the
// projection, and a sub-pixel jitter shifts it (sub-frames with different jitter
// antialias edges). The static bodies' image is kept per jitter; each frame redraws
// only the box the moving bodies cover and lays it on the kept image.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "engine/rig/bodies.h"
#include "engine/rig/pose.h"
#include "vision/optics/camera_model.h"
#include "vision/render/gl_scene.h"

namespace twin::vision {

class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error(what) {}
};

// A reflectance map: a PNG read as 8-bit grey (g / 255 = reflectance; colour converted
// as OpenCV's imread does). Throws RenderError when the file cannot be read.
cv::Mat ReadReflectanceImage(const std::string& file);

class Renderer {
 public:
  // Throws RenderError when no OSMesa context can be created, and core::ModuleError
  // when the OSMesa module is not installed.
  Renderer(const CameraConfig& camera, const rig::Bodies& geometry, const LightConfig& light = {});
  Renderer(const CameraConfig& camera, const rig::Bodies& geometry, const RenderView& view,
           const LightConfig& light = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders one view; returns intensities in [0, 1], row-major, top row first.
  const std::vector<float>& Render(const rig::Pose& pose, double jitter_u_px = 0.0, double jitter_v_px = 0.0);
  // the board alone before a uniform grey background, lit by the scene's lamp, at the
  // pose p_C = R p_B + t in OpenCV's camera frame (x right, y down, z forward)
  const std::vector<float>& RenderBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB, const cv::Vec3d& t_CB,
                                        double jitter_u_px = 0.0, double jitter_v_px = 0.0);
  const RenderView& view() const { return view_; }

  // The bench in two parts (Render is both): the static bodies' image for a jitter,
  // drawn once and kept, and the box the moving bodies cover, redrawn each time.
  using PixelBox = vision::PixelBox;
  const std::vector<float>& StaticLayer(double jitter_u_px, double jitter_v_px);
  PixelBox MovingBox(const rig::Pose& pose, double jitter_u_px, double jitter_v_px) const;
  // the image inside `box` (which must hold MovingBox's) alone, written to `out` (its
  // top-left pixel first, rows `out_stride` floats apart)
  void ComposeMoving(const rig::Pose& pose, double jitter_u_px, double jitter_v_px, const PixelBox& box, float* out,
                     size_t out_stride);

 private:
  // the static bodies' image for one jitter (the camera's sub-frames use a fixed set)
  struct Layer {
    double jitter_u_px = 0, jitter_v_px = 0;
    std::vector<float> gray;
  };
  static constexpr size_t kMaxLayers = 64;

  RenderView view_;
  rig::Bodies geometry_;
  CameraPose pose_;
  std::optional<std::pair<cv::Vec3d, cv::Vec3d>> cart_mesh_bounds_;  // in the cart's frame
  std::unique_ptr<GlScene> gl_;
  std::vector<float> gray_;
  std::vector<Layer> layers_;
};

}  // namespace twin::vision
