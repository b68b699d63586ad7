// The bodies' GL primitives (gl_bodies.h), drawn with the fixed-function pipeline.
#include "vision/render/gl_bodies.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace twin::vision::gl {

// a lit parallelogram o + s·du + t·dv (s, t in [0, 1]) of reflectance ρ, divided
// nu × nv so that per-vertex lighting follows the lamp's fall-off; with `cull`, only
// the quads that can reach its box
void Panel(V3 o, V3 du, V3 dv, V3 normal, int nu, int nv, float rho, const TextureMap* texture,
           const BoxCull* cull) {
  glColor3f(rho, rho, rho);
  glNormal3d(normal.x, normal.y, normal.z);
  glBegin(GL_QUADS);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double s0 = double(i) / nu, s1 = double(i + 1) / nu, t0 = double(j) / nv, t1 = double(j + 1) / nv;
      const V3 corners[4] = {o + s0 * du + t0 * dv, o + s1 * du + t0 * dv, o + s1 * du + t1 * dv,
                             o + s0 * du + t1 * dv};
      if (cull && cull->Misses(corners)) continue;
      for (const V3& p : corners) {
        if (texture)
          glTexCoord2d((p.x - texture->offset_m) / texture->width_m,
                       1.0 - (p.y - texture->bottom_m) / texture->height_m);
        glVertex3d(p.x, p.y, p.z);
      }
    }
  }
  glEnd();
}

// the visible faces of an axis-aligned box (front, top, bottom, sides; the camera is in front)
void Box(V3 lo, V3 hi, float rho, const BoxCull* cull) {
  const V3 dx{hi.x - lo.x, 0, 0}, dy{0, hi.y - lo.y, 0}, dz{0, 0, hi.z - lo.z};
  const int nx = 1 + static_cast<int>(dx.x / 0.05), ny = 1 + static_cast<int>(dy.y / 0.05),
            nz = 1 + static_cast<int>(dz.z / 0.05);
  Panel({lo.x, lo.y, hi.z}, dx, dy, {0, 0, 1}, nx, ny, rho, nullptr, cull);   // front
  Panel({lo.x, hi.y, lo.z}, dx, dz, {0, 1, 0}, nx, nz, rho, nullptr, cull);   // top
  Panel({lo.x, lo.y, lo.z}, dx, dz, {0, -1, 0}, nx, nz, rho, nullptr, cull);  // bottom
  Panel({lo.x, lo.y, lo.z}, dz, dy, {-1, 0, 0}, nz, ny, rho, nullptr, cull);  // left
  Panel({hi.x, lo.y, lo.z}, dz, dy, {1, 0, 0}, nz, ny, rho, nullptr, cull);   // right
}

// a solid cylinder from `base` along the unit vector `axis` (in the plane z = const):
// its side and its two end disks, wound counter-clockwise seen from outside. A closed
// convex body hides its back faces behind its front ones, so they are culled rather
// than rasterized and failed by the depth test: the same pixels for half the triangles
// (the side's back half is most of a sub-frame's moving draw)
void Cylinder(V3 base, V3 axis, double radius, double length, float rho) {
  constexpr int kSides = 16, kRings = 10;
  const V3 side{-axis.y, axis.x, 0.0}, front{0, 0, 1};  // (side, front, axis) right-handed
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glColor3f(rho, rho, rho);
  double cos_a[kSides + 1], sin_a[kSides + 1];  // of the angles 2π k / kSides
  for (int k = 0; k <= kSides; ++k) {
    cos_a[k] = std::cos(2 * M_PI * k / kSides);
    sin_a[k] = std::sin(2 * M_PI * k / kSides);
  }
  glBegin(GL_QUADS);
  for (int k = 0; k < kSides; ++k) {
    for (int j = 0; j < kRings; ++j) {
      const double l0 = length * j / kRings, l1 = length * (j + 1) / kRings;
      for (const auto& [i, l] : {std::pair{k, l0}, {k + 1, l0}, {k + 1, l1}, {k, l1}}) {
        const V3 n = cos_a[i] * side + sin_a[i] * front;
        const V3 p = base + l * axis + radius * n;
        glNormal3d(n.x, n.y, n.z);
        glVertex3d(p.x, p.y, p.z);
      }
    }
  }
  glEnd();
  for (const double end : {0.0, 1.0}) {
    // the far end's disk faces +axis (angles counter-clockwise seen from there), the
    // base's faces −axis (clockwise)
    const double outward = end > 0 ? 1.0 : -1.0;
    const V3 centre = base + end * length * axis;
    glNormal3d(outward * axis.x, outward * axis.y, outward * axis.z);
    glBegin(GL_TRIANGLE_FAN);
    glVertex3d(centre.x, centre.y, centre.z);
    for (int k = 0; k <= kSides; ++k) {
      const V3 p = centre + radius * (cos_a[k] * side + outward * sin_a[k] * front);
      glVertex3d(p.x, p.y, p.z);
    }
    glEnd();
  }
  glDisable(GL_CULL_FACE);
}

// a disk facing the camera (+z)
void Cap(V3 centre, double radius, float rho) {
  glColor3f(rho, rho, rho);
  glNormal3d(0, 0, 1);
  glBegin(GL_TRIANGLE_FAN);
  glVertex3d(centre.x, centre.y, centre.z);
  for (int i = 0; i <= 24; ++i) {
    const double a = 2 * M_PI * i / 24;
    glVertex3d(centre.x + radius * std::cos(a), centre.y + radius * std::sin(a), centre.z);
  }
  glEnd();
}

// a mesh of reflectance ρ shifted by dx along x, flat-shaded, lit on both sides so
// that a file's winding does not matter (the existing bodies stay one-sided)
void DrawMesh(const Mesh& m, float rho, double dx) {
  glColor3f(rho, rho, rho);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glPushMatrix();
  glTranslated(dx, 0.0, 0.0);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, m.xyz.data());
  glNormalPointer(GL_FLOAT, 0, m.normals.data());
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(m.xyz.size() / 3));
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  glPopMatrix();
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
}

}  // namespace twin::vision::gl
