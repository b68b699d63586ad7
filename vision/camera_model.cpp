#include "vision/camera_model.h"

#include <cmath>
#include <stdexcept>

namespace twin::vision {
namespace {
using Vec3 = std::array<double, 3>;
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Normalized(const Vec3& a) {
  const double n = std::sqrt(Dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}
}  // namespace

std::optional<core::Problem> CameraConfig::Validate() const {
  try {
    LookAt(*this);
  } catch (const std::invalid_argument& e) {
    return core::Problem{"look_at_m", e.what()};
  }
  return std::nullopt;
}

CameraPose LookAt(const CameraConfig& c) {
  const Vec3 forward = Sub(c.look_at_m, c.position_m);
  if (Dot(forward, forward) < 1e-12) throw std::invalid_argument("camera look_at_m must differ from position_m");
  const Vec3 back = Normalized({-forward[0], -forward[1], -forward[2]});  // camera +z
  const Vec3 right_raw = Cross({0, 1, 0}, back);
  if (Dot(right_raw, right_raw) < 1e-12) throw std::invalid_argument("the camera must not look straight up or down");
  const Vec3 right = Normalized(right_raw);
  const Vec3 up = Cross(back, right);
  CameraPose p;
  for (int i = 0; i < 3; ++i) {
    p.R_WC[i][0] = right[i];
    p.R_WC[i][1] = up[i];
    p.R_WC[i][2] = back[i];
  }
  p.p_WC = c.position_m;
  return p;
}

Pixel ProjectWorld(const CameraConfig& c, const CameraPose& pose, const Vec3& p_W) {
  const Vec3 d = Sub(p_W, pose.p_WC);
  // p_C = R_WC' (p_W - p_WC)
  const double x = pose.R_WC[0][0] * d[0] + pose.R_WC[1][0] * d[1] + pose.R_WC[2][0] * d[2];
  const double y = pose.R_WC[0][1] * d[0] + pose.R_WC[1][1] * d[1] + pose.R_WC[2][1] * d[2];
  const double z = pose.R_WC[0][2] * d[0] + pose.R_WC[1][2] * d[1] + pose.R_WC[2][2] * d[2];
  const double depth = -z;  // points in front have z < 0
  return {c.fx_px() * x / depth + c.cx_px(), c.fx_px() * (-y) / depth + c.cy_px()};
}

bool PixelToWorldPlane(const CameraConfig& c, const CameraPose& pose, Pixel px, double* x_W, double* y_W) {
  // ray direction in C, then in W
  const Vec3 ray_C{(px.u - c.cx_px()) / c.fx_px(), -(px.v - c.cy_px()) / c.fx_px(), -1.0};
  Vec3 ray_W{};
  for (int i = 0; i < 3; ++i) ray_W[i] = pose.R_WC[i][0] * ray_C[0] + pose.R_WC[i][1] * ray_C[1] + pose.R_WC[i][2] * ray_C[2];
  if (std::abs(ray_W[2]) < 1e-12) return false;
  const double s = -pose.p_WC[2] / ray_W[2];
  *x_W = pose.p_WC[0] + s * ray_W[0];
  *y_W = pose.p_WC[1] + s * ray_W[1];
  return s > 0;
}

}  // namespace twin::vision
