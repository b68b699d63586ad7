#include "vision/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/core/module.h"
#include "vision/pixels/pixel_loops.h"
#include "vision/render/png_file.h"
#include "vision/render/rig_meshes.h"

namespace twin::vision {
namespace {

std::unique_ptr<GlScene> MakeGlScene(const GlSceneSetup& setup) {
  static MakeGlSceneFn* const make = core::ModuleFunction<MakeGlSceneFn>(kGlModule, kMakeGlSceneSymbol);
  std::string error;
  std::unique_ptr<GlScene> scene(make(setup, &error));
  if (!scene) throw RenderError(error);
  return scene;
}

}  // namespace

cv::Mat ReadReflectanceImage(const std::string& file) {
  std::error_code ec;  // a symlink loop, say: the message, not a filesystem_error
  if (!std::filesystem::is_regular_file(file, ec)) throw RenderError(file + ": cannot open the file");
  std::string error;
  const cv::Mat image = ReadPngGray(file, &error);
  if (image.empty()) throw RenderError(file + ": " + error);
  return image;
}

Renderer::Renderer(const CameraConfig& camera, const rig::Bodies& geometry, const LightConfig& light)
    : Renderer(camera, geometry, RenderView::Native(camera), light) {}

Renderer::Renderer(const CameraConfig& camera, const rig::Bodies& geometry, const RenderView& view,
                   const LightConfig& light)
    : view_(view), geometry_(geometry), pose_(LookAt(camera)) {
  GlSceneSetup setup{view, light, pose_, geometry, {}, {}, {}};
  if (geometry.wall.texture) setup.wall_texture = ReadReflectanceImage(geometry.wall.texture->file);
  RigMeshes meshes = ReadRigMeshes(geometry, view, pose_);
  setup.cart_mesh = std::move(meshes.cart);
  setup.clutter = std::move(meshes.clutter);
  if (setup.cart_mesh) cart_mesh_bounds_ = std::pair{setup.cart_mesh->lo_m, setup.cart_mesh->hi_m};
  gl_ = MakeGlScene(setup);
  gray_.resize(static_cast<size_t>(view_.width_px) * static_cast<size_t>(view_.height_px));
}

Renderer::~Renderer() = default;

namespace {
// the red channel of an RGBA render as intensities (the bodies are grey)
void ToIntensity(const std::uint8_t* rgba, std::vector<float>& gray) {
  for (size_t i = 0; i < gray.size(); ++i) gray[i] = rgba[4 * i] * (1.0f / 255.0f);
}
}  // namespace

const std::vector<float>& Renderer::RenderBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB,
                                                const cv::Vec3d& t_CB, double jitter_u_px, double jitter_v_px) {
  ToIntensity(gl_->DrawBoard(board, R_CB, t_CB, jitter_u_px, jitter_v_px), gray_);
  return gray_;
}

Renderer::PixelBox Renderer::MovingBox(const rig::Pose& pose, double jitter_u_px, double jitter_v_px) const {
  // the render's pinhole image of points around the moving bodies, with a margin
  const rig::Bodies& g = geometry_;
  const double a = pose.cart_position_m, th = pose.pendulum_angle_rad, r = g.rod.diameter_m / 2;
  const double reach = std::max(r, g.pivot.radius_m);
  const double tip_x = a - g.rod.length_m * std::sin(th), tip_y = g.rod.length_m * std::cos(th);
  // the cart: its box, or its mesh's bounds
  double cx0 = -g.cart.width_m / 2, cx1 = g.cart.width_m / 2, cy0 = g.cart.top_above_pivot_m - g.cart.height_m,
         cy1 = g.cart.top_above_pivot_m, cz0 = -g.cart.depth_m, cz1 = 0.0;
  if (cart_mesh_bounds_) {
    const auto& [lo, hi] = *cart_mesh_bounds_;
    cx0 = lo[0], cx1 = hi[0], cy0 = lo[1], cy1 = hi[1], cz0 = lo[2], cz1 = hi[2];
  }
  const double x0 = std::min(a + cx0, tip_x - reach), x1 = std::max(a + cx1, tip_x + reach);
  const double y0 = std::min(cy0, tip_y - reach), y1 = std::max(cy1, tip_y + reach);
  const double z0 = std::min(cz0, 0.0), z1 = std::max(cz1, 2 * r + g.pivot.gap_m);
  const int w = view_.width_px, h = view_.height_px;
  double u0 = w, u1 = -1, v0 = h, v1 = -1;
  const cv::Matx33d R_CW = pose_.R_WC.t();
  for (double x : {x0, x1}) {
    for (double y : {y0, y1}) {
      for (double z : {z0, z1}) {
        const ViewPoint p = SeenAt(view_, R_CW, pose_.p_WC, {x, y, z}, jitter_u_px, jitter_v_px);
        if (p.depth_m < kNearPlane_m) return {0, 0, w - 1, h - 1};  // at or behind the near plane: all of it
        u0 = std::min(u0, p.u_px), u1 = std::max(u1, p.u_px), v0 = std::min(v0, p.v_px), v1 = std::max(v1, p.v_px);
      }
    }
  }
  const int margin = 3;
  // a body far larger than the view projects far outside it: the box is the image's at
  // most (and the conversion to int stays defined)
  auto within = [](double x, int n) { return std::isnan(x) ? 0.0 : std::clamp(x, -8.0, n + 8.0); };
  u0 = within(u0, w), u1 = within(u1, w), v0 = within(v0, h), v1 = within(v1, h);
  PixelBox box{static_cast<int>(std::floor(u0)) - margin, static_cast<int>(std::floor(v0)) - margin,
               static_cast<int>(std::ceil(u1)) + margin, static_cast<int>(std::ceil(v1)) + margin};
  box.col0 = std::clamp(box.col0, 0, w - 1), box.col1 = std::clamp(box.col1, 0, w - 1);
  box.row0 = std::clamp(box.row0, 0, h - 1), box.row1 = std::clamp(box.row1, 0, h - 1);
  return box;
}

const std::vector<float>& Renderer::StaticLayer(double jitter_u_px, double jitter_v_px) {
  for (const Layer& l : layers_)
    if (l.jitter_u_px == jitter_u_px && l.jitter_v_px == jitter_v_px) return l.gray;
  if (layers_.size() >= kMaxLayers) layers_.erase(layers_.begin());
  Layer layer{jitter_u_px, jitter_v_px, std::vector<float>(gray_.size())};
  ToIntensity(gl_->DrawStatic(jitter_u_px, jitter_v_px), layer.gray);
  layers_.push_back(std::move(layer));
  return layers_.back().gray;
}

void Renderer::ComposeMoving(const rig::Pose& pose, double jitter_u_px, double jitter_v_px, const PixelBox& box,
                             float* out, size_t out_stride) {
  // what moves (and the rail and stops it may pass in front of or behind) inside the
  // box, laid on the static layer where it was drawn
  const std::vector<float>& layer = StaticLayer(jitter_u_px, jitter_v_px);
  const BoxPixels drawn_box = gl_->DrawMoving(pose, jitter_u_px, jitter_v_px, box);
  const int w = view_.width_px, box_w = box.col1 - box.col0 + 1;
  const pixels::Table& loops = pixels::Loops();
  for (int row = box.row0; row <= box.row1; ++row) {
    // the box's rows come bottom-up; drawn where the depth is below the cleared 1.0,
    // else the layer
    const size_t from = static_cast<size_t>(box.row1 - row) * static_cast<size_t>(box_w);
    loops.lay_drawn(static_cast<size_t>(box_w), drawn_box.rgba + 4 * from, drawn_box.depth + from,
                    layer.data() + static_cast<size_t>(row) * static_cast<size_t>(w) + static_cast<size_t>(box.col0),
                    out + static_cast<size_t>(row - box.row0) * out_stride);
  }
}

const std::vector<float>& Renderer::Render(const rig::Pose& pose, double jitter_u_px, double jitter_v_px) {
  // the static bodies drawn once per jitter, each frame only the box the moving ones
  // cover: the same pixels as drawing everything, for the cost of a small box
  const std::vector<float>& layer = StaticLayer(jitter_u_px, jitter_v_px);
  const PixelBox box = MovingBox(pose, jitter_u_px, jitter_v_px);
  std::copy(layer.begin(), layer.end(), gray_.begin());
  const size_t w = static_cast<size_t>(view_.width_px);
  ComposeMoving(pose, jitter_u_px, jitter_v_px, box,
                gray_.data() + static_cast<size_t>(box.row0) * w + static_cast<size_t>(box.col0), w);
  return gray_;
}

}  // namespace twin::vision
