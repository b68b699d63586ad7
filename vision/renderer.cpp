#include "vision/renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cmath>

namespace twin::vision {

struct Renderer::Context {
  OSMesaContext ctx = nullptr;
  ~Context() {
    if (ctx) OSMesaDestroyContext(ctx);
  }
};

namespace {

void Quad(double x0, double y0, double x1, double y1, double z, float g) {
  glColor3f(g, g, g);
  glBegin(GL_QUADS);
  glVertex3d(x0, y0, z);
  glVertex3d(x1, y0, z);
  glVertex3d(x1, y1, z);
  glVertex3d(x0, y1, z);
  glEnd();
}

void Disk(double cx, double cy, double r, double z, float g) {
  glColor3f(g, g, g);
  glBegin(GL_TRIANGLE_FAN);
  glVertex3d(cx, cy, z);
  for (int i = 0; i <= 24; ++i) {
    const double a = 2 * M_PI * i / 24;
    glVertex3d(cx + r * std::cos(a), cy + r * std::sin(a), z);
  }
  glEnd();
}

}  // namespace

Renderer::Renderer(const CameraConfig& camera, const BenchGeometry& geometry)
    : Renderer(camera, geometry, RenderView::Native(camera)) {}

Renderer::Renderer(const CameraConfig& camera, const BenchGeometry& geometry, const RenderView& view)
    : ctx_(std::make_unique<Context>()), camera_(camera), view_(view), pose_(LookAt(camera)), geometry_(geometry) {
  const int w = view_.width_px, h = view_.height_px;
  ctx_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 16, 0, 0, nullptr);
  if (!ctx_->ctx) throw RenderError("OSMesa could not create an off-screen GL context");
  rgba_.resize(static_cast<size_t>(w) * h * 4);
  gray_.resize(static_cast<size_t>(w) * h);
  if (!OSMesaMakeCurrent(ctx_->ctx, rgba_.data(), GL_UNSIGNED_BYTE, w, h)) {
    throw RenderError("OSMesa could not bind the frame buffer");
  }
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 is the top row
}

Renderer::~Renderer() = default;

void Renderer::Begin(double jitter_u_px, double jitter_v_px, float background) {
  const int w = view_.width_px, h = view_.height_px;
  OSMesaMakeCurrent(ctx_->ctx, rgba_.data(), GL_UNSIGNED_BYTE, w, h);
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  glViewport(0, 0, w, h);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glShadeModel(GL_SMOOTH);
  glClearColor(background, background, background, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  // projection from the intrinsics: pixel centres at integer (u, v), jitter added
  const double n = 0.05, f = 10.0, fx = view_.fx_px;
  const double cx = view_.cx_px + 0.5 + jitter_u_px, cy = view_.cy_px + 0.5 + jitter_v_px;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glFrustum(-cx * n / fx, (w - cx) * n / fx, -(h - cy) * n / fx, cy * n / fx, n, f);
}

const std::vector<float>& Renderer::Finish() {
  glFinish();
  for (size_t i = 0; i < gray_.size(); ++i) gray_[i] = rgba_[4 * i] * (1.0f / 255.0f);
  return gray_;
}

const std::vector<float>& Renderer::RenderBoard(const Checkerboard& board, const cv::Matx33d& R_CB,
                                                const cv::Vec3d& t_CB, double jitter_u_px, double jitter_v_px) {
  Begin(jitter_u_px, jitter_v_px, 0.45f);
  // OpenCV's camera frame to GL's (y up, z back): flip y and z
  double m[16] = {0};
  for (int r = 0; r < 3; ++r) {
    const double sign = r == 0 ? 1.0 : -1.0;
    for (int c = 0; c < 3; ++c) m[c * 4 + r] = sign * R_CB(r, c);
    m[12 + r] = sign * t_CB[r];
  }
  m[15] = 1;
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(m);
  const double s = board.square_m;
  // white card with one square of margin around the (cols + 1) × (rows + 1) squares
  Quad(-2 * s, -2 * s, (board.cols + 1) * s, (board.rows + 1) * s, 0.0, 0.90f);
  for (int j = -1; j < board.rows; ++j) {
    for (int i = -1; i < board.cols; ++i) {
      if ((i + j) % 2 != 0) continue;
      Quad(i * s, j * s, (i + 1) * s, (j + 1) * s, 0.0, 0.05f);
    }
  }
  return Finish();
}

const std::vector<float>& Renderer::Render(const BenchPose& pose, double jitter_u_px, double jitter_v_px) {
  Begin(jitter_u_px, jitter_v_px, 0.7f);
  // view: the inverse of the camera pose
  const auto& R = pose_.R_WC;
  const auto& p = pose_.p_WC;
  double view[16] = {0};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) view[c * 4 + r] = R(c, r);  // column-major R'
    view[12 + r] = -(R(0, r) * p[0] + R(1, r) * p[1] + R(2, r) * p[2]);
  }
  view[15] = 1;
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view);

  const BenchGeometry& g = geometry_;
  // wall with a soft light from above
  glBegin(GL_QUADS);
  glColor3f(0.80f, 0.80f, 0.80f);
  glVertex3d(-3, 3, -0.2);
  glVertex3d(3, 3, -0.2);
  glColor3f(0.66f, 0.66f, 0.66f);
  glVertex3d(3, -0.12, -0.2);
  glVertex3d(-3, -0.12, -0.2);
  glEnd();
  // bench top edge below the rail
  Quad(-3, -3, 3, -0.12, -0.1, 0.42f);
  // rail and its end stops
  const double rail_top = -g.cart_height_m + 0.01 + 0.005;
  Quad(-g.rail_half_length_m, rail_top - g.rail_height_m, g.rail_half_length_m, rail_top, -0.02, 0.50f);
  for (double s : {-1.0, 1.0}) {
    const double x = s * g.rail_half_length_m;
    Quad(x - 0.015, rail_top - g.rail_height_m - 0.02, x + 0.015, rail_top + 0.02, -0.015, 0.30f);
  }
  // cart: its top edge 0.01 m above the pivot
  const double a = pose.cart_position_m;
  Quad(a - g.cart_width_m / 2, 0.01 - g.cart_height_m, a + g.cart_width_m / 2, 0.01, 0.0, 0.24f);
  // rod from the pivot along (-sin θ, cos θ)
  const double th = pose.pendulum_angle_rad;
  const double dx = -std::sin(th), dy = std::cos(th);
  const double nx = dy * g.rod_width_m / 2, ny = -dx * g.rod_width_m / 2;
  glColor3f(0.06f, 0.06f, 0.06f);
  glBegin(GL_QUADS);
  glVertex3d(a + nx, ny, 0.0);
  glVertex3d(a - nx, -ny, 0.0);
  glVertex3d(a - nx + dx * g.rod_length_m, -ny + dy * g.rod_length_m, 0.0);
  glVertex3d(a + nx + dx * g.rod_length_m, ny + dy * g.rod_length_m, 0.0);
  glEnd();
  Disk(a, 0.0, 0.011, 0.0, 0.62f);
  return Finish();
}

}  // namespace twin::vision
