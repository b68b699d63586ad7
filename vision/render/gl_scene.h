// What the OSMesa module draws for the renderer (renderer.h). The module is
// renderer_gl.cpp, built as libtwin_gl.so and opened on the first render
// (engine/core/module.h), so that commands which never render do not load OSMesa and
// LLVM. It draws into an RGBA frame buffer of the view's size, row 0 at the top; the
// renderer turns that into intensities and composes the layers.
#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/matx.hpp>
#include <string>

#include "engine/rig/pose.h"
#include "vision/optics/camera_model.h"
#include "vision/render/mesh.h"

namespace twin::vision {

// The pinhole image a render fills: its size and intrinsics (pixel centres at integer
// u, v). A camera with distortion renders a wider field, then remaps (camera_sensor.h).
struct RenderView {
  int width_px = CameraConfig::kWidthPx, height_px = CameraConfig::kHeightPx;
  double fx_px = 0, cx_px = 0, cy_px = 0;
  static RenderView Native(const CameraConfig& c) {
    return {CameraConfig::kWidthPx, CameraConfig::kHeightPx, c.fx_px(), c.cx_px(), c.cy_px()};
  }
};

// pixels [col0, col1] × [row0, row1] of a render, row 0 at the top
struct PixelBox {
  int col0 = 0, row0 = 0, col1 = 0, row1 = 0;
};

// the near plane of the render's projection (m): GL clips what is nearer
inline constexpr double kNearPlane_m = 0.3;

// Where the render's pinhole camera (R_CW = R_WCᵀ, p_WC) sees a world point: the pixel
// (u, v), pixel centres at integers and the jitter added, as GL's projection draws it,
// and the point's depth in front of the camera (m), valid beyond the near plane
struct ViewPoint {
  double u_px, v_px, depth_m;
};
inline ViewPoint SeenAt(const RenderView& view, const cv::Matx33d& R_CW, const cv::Vec3d& p_WC, const cv::Vec3d& p_W,
                        double jitter_u_px, double jitter_v_px) {
  const cv::Vec3d c = R_CW * (p_W - p_WC);
  const double depth = -c[2];
  return {view.cx_px + jitter_u_px + view.fx_px * c[0] / depth, view.cy_px + jitter_v_px - view.fx_px * c[1] / depth,
          depth};
}

// the calibration target (engine/rig/bodies.h)
using rig::CheckerboardTarget;

struct GlSceneSetup {
  RenderView view;
  LightConfig light;
  CameraPose pose;
  rig::Bodies bodies;
  cv::Mat wall_texture;  // 8-bit grey, when bodies.wall has a texture
  // bodies.cart.mesh and bodies.clutter's meshes, read
  std::optional<Mesh> cart_mesh;
  std::vector<Mesh> clutter;
};

// DrawMoving's box as GL reads it: rows of the box's width from the bottom (row1) up,
// RGBA and the 16-bit depth, which is 0xFFFF where nothing was drawn
struct BoxPixels {
  const std::uint8_t* rgba = nullptr;
  const std::uint16_t* depth = nullptr;
};

// Each call draws one picture and returns its pixels (valid until the next call).
class GlScene {
 public:
  virtual ~GlScene() = default;
  // the static bodies (wall, table, rail, stops, clutter) over an opaque background
  virtual const std::uint8_t* DrawStatic(double jitter_u_px, double jitter_v_px) = 0;
  // inside `box` only: what moves, with the rail, the stops and the clutter it may pass
  // in front of or behind; where nothing was drawn the depth says so and the colour is
  // any
  virtual BoxPixels DrawMoving(const rig::Pose& pose, double jitter_u_px, double jitter_v_px, const PixelBox& box) = 0;
  // the board alone before a uniform grey background at p_C = R p_B + t
  virtual const std::uint8_t* DrawBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB, const cv::Vec3d& t_CB,
                                        double jitter_u_px, double jitter_v_px) = 0;
};

// the module's one entry point: a scene, or null with `error` set
using MakeGlSceneFn = GlScene*(const GlSceneSetup& setup, std::string* error);
inline constexpr const char* kGlModule = "libtwin_gl.so";
inline constexpr const char* kMakeGlSceneSymbol = "twin_make_gl_scene";

}  // namespace twin::vision
