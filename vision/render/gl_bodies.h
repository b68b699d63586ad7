// The bodies' GL primitives of the OSMesa module (renderer_gl.cpp): lit panels, boxes,
// cylinders, caps and meshes, and the culling of quads that cannot reach a box. Part
// of libtwin_gl.so, the only code that includes GL.
#pragma once

#include "vision/render/gl_scene.h"
#include "vision/render/mesh.h"

namespace twin::vision::gl {

struct V3 {
  double x, y, z;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }

// Texture coordinates of a wall point: the image repeats every width × height from
// (x = offset, the wall's bottom), its top row up (GL puts the first row at t = 0).
struct TextureMap {
  double width_m = 1, height_m = 1, bottom_m = 0, offset_m = 0;
};

// The quads that can reach a box of the render: one whose corners all project outside
// the box (by a margin for rounding) cannot reach a pixel inside it, for a quad's image
// lies within its corners' when they are in front of the camera. DrawMoving's scissor
// would discard such a quad's pixels, after GL had transformed, lit and set it up; a
// quad with a corner at or behind the near plane is always drawn.
class BoxCull {
 public:
  BoxCull(const CameraPose& pose, const RenderView& view, double jitter_u_px, double jitter_v_px, const PixelBox& box)
      : R_CW_(pose.R_WC.t()), p_WC_(pose.p_WC), view_(view), ju_(jitter_u_px), jv_(jitter_v_px), box_(box) {}
  bool Misses(const V3 (&corners)[4]) const {
    constexpr double kMargin_px = 2.0;
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    for (const V3& c : corners) {
      const ViewPoint p = SeenAt(view_, R_CW_, p_WC_, {c.x, c.y, c.z}, ju_, jv_);
      if (p.depth_m <= kNearPlane_m) return false;
      u0 = std::min(u0, p.u_px), u1 = std::max(u1, p.u_px), v0 = std::min(v0, p.v_px), v1 = std::max(v1, p.v_px);
    }
    return u1 < box_.col0 - kMargin_px || u0 > box_.col1 + kMargin_px || v1 < box_.row0 - kMargin_px ||
           v0 > box_.row1 + kMargin_px;
  }

 private:
  cv::Matx33d R_CW_;
  cv::Vec3d p_WC_;
  RenderView view_;
  double ju_, jv_;
  PixelBox box_;
};

// a lit parallelogram o + s·du + t·dv (s, t in [0, 1]) of reflectance ρ, divided
// nu × nv so that per-vertex lighting follows the lamp's fall-off; with `cull`, only
// the quads that can reach its box
void Panel(V3 o, V3 du, V3 dv, V3 normal, int nu, int nv, float rho, const TextureMap* texture = nullptr,
           const BoxCull* cull = nullptr);

// the visible faces of an axis-aligned box (front, top, bottom, sides; the camera is in front)
void Box(V3 lo, V3 hi, float rho, const BoxCull* cull = nullptr);

// a solid cylinder from `base` along the unit vector `axis` (in the plane z = const):
// its side and its two end disks, wound counter-clockwise seen from outside. A closed
// convex body hides its back faces behind its front ones, so they are culled rather
// than rasterized and failed by the depth test: the same pixels for half the triangles
// (the side's back half is most of a sub-frame's moving draw)
void Cylinder(V3 base, V3 axis, double radius, double length, float rho);

// a disk facing the camera (+z)
void Cap(V3 centre, double radius, float rho);

// a mesh of reflectance ρ shifted by dx along x, flat-shaded, lit on both sides so
// that a file's winding does not matter (the existing bodies stay one-sided)
void DrawMesh(const Mesh& m, float rho, double dx);

}  // namespace twin::vision::gl
