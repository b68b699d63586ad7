// The OSMesa drawing of the bench (gl_scene.h), built as the module libtwin_gl.so: the
// only code of the project that includes GL. Draws in 3D with a depth buffer: the wall
// (z = −0.2 m) and the table's front, the rail and its end stops behind the cart, the
// cart as a box whose front face is the plane z = 0, the rod as a cylinder in front of
// it (its axis in the plane z = r) and the pivot's cap, lit by the scene's lamp and
// ambient light with Lambertian (diffuse) reflection (sensor_model.h: LightConfig), per
// vertex on finely divided surfaces.
#include "vision/render/gl_bodies.h"
#include "vision/render/gl_scene.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace twin::vision {

namespace {

using gl::Box;
using gl::BoxCull;
using gl::Cap;
using gl::Cylinder;
using gl::DrawMesh;
using gl::Panel;
using gl::TextureMap;
using gl::V3;

class OsMesaScene final : public GlScene {
 public:
  explicit OsMesaScene(const GlSceneSetup& setup);
  ~OsMesaScene() override {
    // unbound first: Begin() trusts OSMesaGetCurrentContext(), which a later context
    // made at this one's address must not find
    if (ctx_ && OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    if (ctx_) OSMesaDestroyContext(ctx_);
  }
  OsMesaScene(const OsMesaScene&) = delete;
  OsMesaScene& operator=(const OsMesaScene&) = delete;

  const std::uint8_t* DrawStatic(double jitter_u_px, double jitter_v_px) override;
  BoxPixels DrawMoving(const rig::Pose& pose, double jitter_u_px, double jitter_v_px, const PixelBox& box) override;
  const std::uint8_t* DrawBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB, const cv::Vec3d& t_CB,
                                double jitter_u_px, double jitter_v_px) override;

  // why the context could not be made, empty when it was
  const std::string& failure() const { return failure_; }

 private:
  // with a box, draws are kept inside it and only the depth buffer is cleared (DrawMoving)
  void Begin(double jitter_u_px, double jitter_v_px, float background, const PixelBox* box = nullptr);
  void LoadView();
  void SetUpLighting();
  void DrawWallAndTable();
  void DrawRailAndStops(const BoxCull* cull = nullptr);
  void DrawClutter();
  void DrawBodies(const rig::Pose& pose);
  const std::uint8_t* Finish();

  GlSceneSetup setup_;
  OSMesaContext ctx_ = nullptr;
  GLuint wall_texture_ = 0;
  std::vector<std::uint8_t> rgba_;
  std::vector<std::uint8_t> box_rgba_;    // DrawMoving's box as glReadPixels gives it
  std::vector<std::uint16_t> box_depth_;  // and its depth, 0xFFFF where nothing was drawn
  std::string failure_;
};

OsMesaScene::OsMesaScene(const GlSceneSetup& setup) : setup_(setup) {
  const int w = setup_.view.width_px, h = setup_.view.height_px;
  // llvmpipe rasterizes in the calling thread unless the user sets LP_NUM_THREADS: the
  // boxes redrawn each frame are small, and worker threads would cost more in wake-ups
  // than they save; read when the first
  // context is made. Once for the process: setenv is not safe against another thread's
  // getenv or setenv, and two bench workers make their first contexts together
  static std::once_flag once;
  std::call_once(once, [] { setenv("LP_NUM_THREADS", "0", 0); });
  ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 16, 0, 0, nullptr);
  if (!ctx_) {
    failure_ = "OSMesa could not create an off-screen GL context";
    return;
  }
  rgba_.resize(static_cast<size_t>(w) * h * 4);
  if (!OSMesaMakeCurrent(ctx_, rgba_.data(), GL_UNSIGNED_BYTE, w, h)) {
    failure_ = "OSMesa could not bind the frame buffer";
    return;
  }
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 is the top row
  if (setup_.bodies.wall.texture) {
    const cv::Mat& image = setup_.wall_texture;
    glGenTextures(1, &wall_texture_);
    glBindTexture(GL_TEXTURE_2D, wall_texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    // bilinear: a texture drawn at about the camera's footprint on the wall (the shipped
    // one's 2.5 mm pixels against 2.3 mm) is not minified, so mipmaps would buy nothing
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, image.cols, image.rows, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE, image.data);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);  // the lit colour × the reflectance
  }
}

void OsMesaScene::Begin(double jitter_u_px, double jitter_v_px, float background, const PixelBox* box) {
  const RenderView& view = setup_.view;
  const int w = view.width_px, h = view.height_px;
  if (OSMesaGetCurrentContext() != ctx_) {
    OSMesaMakeCurrent(ctx_, rgba_.data(), GL_UNSIGNED_BYTE, w, h);
    OSMesaPixelStore(OSMESA_Y_UP, 0);
  }
  glViewport(0, 0, w, h);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glDisable(GL_COLOR_MATERIAL);
  glShadeModel(GL_SMOOTH);
  if (box) {
    // GL's window rows count from the bottom; the buffer's row 0 is the top
    glEnable(GL_SCISSOR_TEST);
    glScissor(box->col0, h - 1 - box->row1, box->col1 - box->col0 + 1, box->row1 - box->row0 + 1);
  } else {
    glDisable(GL_SCISSOR_TEST);
  }
  glClearColor(background, background, background, 1.0f);
  glClearDepth(1.0);
  glClear(box ? GL_DEPTH_BUFFER_BIT : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  // projection from the intrinsics: pixel centres at integer (u, v), jitter added; the
  // near plane far enough for the 16-bit depth buffer to resolve 0.1 mm at the bench
  const double n = kNearPlane_m, f = 10.0, fx = view.fx_px;
  const double cx = view.cx_px + 0.5 + jitter_u_px, cy = view.cy_px + 0.5 + jitter_v_px;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glFrustum(-cx * n / fx, (w - cx) * n / fx, -(h - cy) * n / fx, cy * n / fx, n, f);
}

void OsMesaScene::SetUpLighting() {
  // under the current model-view matrix, which takes the lamp's position to the eye
  // I = ρ (a + (1 − a) cos i (d0 / d)²): ambient a from the light model, the lamp's
  // diffuse share with quadratic attenuation normalized at the bench's origin
  const auto& L = setup_.light.position_m;
  const double d0_2 = L[0] * L[0] + L[1] * L[1] + L[2] * L[2];
  const float ambient[4] = {float(setup_.light.ambient), float(setup_.light.ambient), float(setup_.light.ambient),
                            1.0f};
  const float diffuse[4] = {float(1 - setup_.light.ambient), float(1 - setup_.light.ambient),
                            float(1 - setup_.light.ambient), 1.0f};
  const float none[4] = {0, 0, 0, 1};
  const float position[4] = {float(L[0]), float(L[1]), float(L[2]), 1.0f};  // in W: set under the view matrix
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_AMBIENT, none);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, none);
  glLightfv(GL_LIGHT0, GL_POSITION, position);
  glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, 0.0f);
  glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, 0.0f);
  glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, static_cast<float>(1.0 / d0_2));
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_NORMALIZE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
}

const std::uint8_t* OsMesaScene::Finish() {
  glFinish();
  return rgba_.data();
}

const std::uint8_t* OsMesaScene::DrawBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB,
                                           const cv::Vec3d& t_CB, double jitter_u_px, double jitter_v_px) {
  Begin(jitter_u_px, jitter_v_px, 0.45f);
  // lit by the scene's lamp: its position set under the view matrix, as in Render()
  glMatrixMode(GL_MODELVIEW);
  LoadView();
  SetUpLighting();
  glDisable(GL_DEPTH_TEST);  // one plane: the squares lie on the card
  // OpenCV's camera frame to GL's (y up, z back): flip y and z
  double m[16] = {0};
  for (int r = 0; r < 3; ++r) {
    const double sign = r == 0 ? 1.0 : -1.0;
    for (int c = 0; c < 3; ++c) m[c * 4 + r] = sign * R_CB(r, c);
    m[12 + r] = sign * t_CB[r];
  }
  m[15] = 1;
  glLoadMatrixd(m);
  const double s = board.square_m;
  const V3 du{s, 0, 0}, dv{0, s, 0}, toward_camera{0, 0, -1};  // the board's z points away from the camera
  // white card with one square of margin around the (cols + 1) × (rows + 1) squares
  const float white = static_cast<float>(board.white_reflectance), black = static_cast<float>(board.black_reflectance);
  Panel({-2 * s, -2 * s, 0}, {(board.cols + 3) * s, 0, 0}, {0, (board.rows + 3) * s, 0}, toward_camera, board.cols + 3,
        board.rows + 3, white);
  for (int j = -1; j < board.rows; ++j) {
    for (int i = -1; i < board.cols; ++i) {
      if ((i + j) % 2 != 0) continue;
      Panel({i * s, j * s, 0}, du, dv, toward_camera, 1, 1, black);
    }
  }
  return Finish();
}

void OsMesaScene::LoadView() {
  // the inverse of the camera pose
  const auto& R = setup_.pose.R_WC;
  const auto& p = setup_.pose.p_WC;
  double view[16] = {0};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) view[c * 4 + r] = R(c, r);  // column-major R'
    view[12 + r] = -(R(0, r) * p[0] + R(1, r) * p[1] + R(2, r) * p[2]);
  }
  view[15] = 1;
  glLoadMatrixd(view);
}

void OsMesaScene::DrawWallAndTable() {
  const rig::Bodies& g = setup_.bodies;
  // the wall and the table's front, finely divided for the lamp's fall-off
  const rig::WallBody& w = g.wall;
  const V3 wall_width{2 * w.half_width_m, 0, 0}, wall_height{0, w.top_m - w.bottom_m, 0};
  if (w.texture) {
    const TextureMap map{w.texture->width_m, w.texture->height_m, w.bottom_m, w.texture->offset_m};
    glEnable(GL_TEXTURE_2D);
    Panel({-w.half_width_m, w.bottom_m, w.z_m}, wall_width, wall_height, {0, 0, 1}, 30, 16, 1.0f, &map);
    glDisable(GL_TEXTURE_2D);
  } else {
    Panel({-w.half_width_m, w.bottom_m, w.z_m}, wall_width, wall_height, {0, 0, 1}, 30, 16, float(w.reflectance));
  }
  const rig::TableBody& t = g.table;
  Panel({-t.half_width_m, t.bottom_m, t.front_z_m}, {2 * t.half_width_m, 0, 0}, {0, t.top_m - t.bottom_m, 0}, {0, 0, 1},
        30, 4, float(t.reflectance));
}

void OsMesaScene::DrawRailAndStops(const BoxCull* cull) {
  const rig::Bodies& g = setup_.bodies;
  const rig::RailBody& rail = g.rail;
  const double rail_top = g.cart.top_above_pivot_m - g.cart.height_m + rail.top_above_cart_bottom_m;
  const double rail_back = rail.front_z_m - rail.depth_m;
  Box({-g.rail_half_length_m, rail_top - rail.height_m, rail_back}, {g.rail_half_length_m, rail_top, rail.front_z_m},
      float(rail.reflectance), cull);
  const rig::EndStops& stop = g.end_stops;
  for (double side : {-1.0, 1.0}) {
    const double x = side * g.rail_half_length_m;
    Box({x - stop.width_m / 2, rail_top - rail.height_m - stop.beyond_rail_m, stop.front_z_m - stop.depth_m},
        {x + stop.width_m / 2, rail_top + stop.beyond_rail_m, stop.front_z_m}, float(stop.reflectance), cull);
  }
}

void OsMesaScene::DrawClutter() {
  for (size_t i = 0; i < setup_.clutter.size(); ++i)
    DrawMesh(setup_.clutter[i], float(setup_.bodies.clutter[i].reflectance), 0.0);
}

void OsMesaScene::DrawBodies(const rig::Pose& pose) {
  const rig::Bodies& g = setup_.bodies;
  // the cart: its front face the plane z = 0, its top edge above the pivot
  const double a = pose.cart_position_m;
  const rig::CartBody& cart = g.cart;
  if (setup_.cart_mesh) {
    DrawMesh(*setup_.cart_mesh, float(cart.reflectance), a);
  } else {
    Box({a - cart.width_m / 2, cart.top_above_pivot_m - cart.height_m, -cart.depth_m},
        {a + cart.width_m / 2, cart.top_above_pivot_m, 0.0}, float(cart.reflectance));
  }
  // the rod: a cylinder from the pivot along (−sin θ, cos θ), touching the cart's front
  const double th = pose.pendulum_angle_rad, r = g.rod.diameter_m / 2;
  Cylinder({a, 0.0, r}, {-std::sin(th), std::cos(th), 0.0}, r, g.rod.length_m, float(g.rod.reflectance));
  // the pivot's cap in front of the rod
  Cap({a, 0.0, 2 * r + g.pivot.gap_m}, g.pivot.radius_m, float(g.pivot.reflectance));
}

const std::uint8_t* OsMesaScene::DrawStatic(double jitter_u_px, double jitter_v_px) {
  Begin(jitter_u_px, jitter_v_px, 0.7f);
  glMatrixMode(GL_MODELVIEW);
  LoadView();
  SetUpLighting();
  DrawWallAndTable();
  DrawRailAndStops();
  DrawClutter();
  return Finish();
}

BoxPixels OsMesaScene::DrawMoving(const rig::Pose& pose, double jitter_u_px, double jitter_v_px, const PixelBox& box) {
  // the box's colour is not cleared (a scissored colour clear cost more than the
  // draw's own fill): its depth is, and a pixel this draw reached has a depth below the
  // cleared 1.0 (every draw here is depth-tested, with writes, and lies well inside the
  // far plane), so the depth says which pixels hold this draw's colour
  Begin(jitter_u_px, jitter_v_px, 0.0f, &box);
  glMatrixMode(GL_MODELVIEW);
  LoadView();
  SetUpLighting();
  const BoxCull cull(setup_.pose, setup_.view, jitter_u_px, jitter_v_px, box);
  DrawRailAndStops(&cull);
  DrawClutter();
  DrawBodies(pose);
  // read the box alone: glFinish would have OSMesa copy the whole frame to rgba_
  const int h = setup_.view.height_px;
  const int box_w = box.col1 - box.col0 + 1, box_h = box.row1 - box.row0 + 1;
  box_rgba_.resize(static_cast<size_t>(box_w) * box_h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(box.col0, h - 1 - box.row1, box_w, box_h, GL_RGBA, GL_UNSIGNED_BYTE, box_rgba_.data());
  box_depth_.resize(static_cast<size_t>(box_w) * box_h);
  glPixelStorei(GL_PACK_ALIGNMENT, 2);
  glReadPixels(box.col0, h - 1 - box.row1, box_w, box_h, GL_DEPTH_COMPONENT, GL_UNSIGNED_SHORT, box_depth_.data());
  glDisable(GL_SCISSOR_TEST);
  return {box_rgba_.data(), box_depth_.data()};
}

}  // namespace
}  // namespace twin::vision

extern "C" twin::vision::GlScene* twin_make_gl_scene(const twin::vision::GlSceneSetup& setup, std::string* error) {
  try {
    auto scene = std::make_unique<twin::vision::OsMesaScene>(setup);
    if (!scene->failure().empty()) {
      *error = scene->failure();
      return nullptr;
    }
    return scene.release();
  } catch (const std::exception& e) {
    *error = e.what();
    return nullptr;
  }
}
