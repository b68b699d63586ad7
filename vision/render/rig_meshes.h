// A rig's meshes (the cart's and the clutter's), read for the renderer, and what they
// cost each render. Every render draws every mesh triangle (the static layer once per
// sub-frame jitter, each sub-frame's moving box again, since clutter may hide the cart)
// and fills the pixels each covers, so a frame's cost is bounded by bounding both, over
// all of a rig's meshes: at most kMaxDrawnTriangles triangles, and at most
// kMaxFillImages images' worth of pixels filled (each triangle's projected area within
// the view, summed: the depth complexity; a closed object covers its silhouette about
// twice). docs/resources.md gives the time a frame takes at these bounds.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/rig/bodies.h"
#include "vision/render/gl_scene.h"
#include "vision/render/mesh.h"
#include "vision/render/renderer.h"

namespace twin::vision {

inline constexpr size_t kMaxDrawnTriangles = 200'000;
inline constexpr double kMaxFillImages = 16;

struct MeshCost {
  size_t triangles = 0;
  double fill_images = 0;  // pixels filled / the view's pixels
};
// A mesh as the render's camera sees it; a triangle reaching the near plane counts as
// a whole image (GL clips it, and what is left may cover the view).
MeshCost DrawCost(const Mesh& mesh, const RenderView& view, const CameraPose& pose);

// A mesh that cannot be read, or that takes the rig's meshes over a bound, at its key:
// the cart's (clutter_index < 0) or clutter[clutter_index]'s mesh.file
class MeshError : public RenderError {
 public:
  MeshError(int clutter_index, const std::string& what) : RenderError(what), clutter_index(clutter_index) {}
  int clutter_index;
};

struct RigMeshes {
  std::optional<Mesh> cart;  // placed at the travel's centre
  std::vector<Mesh> clutter;
};
// Each distinct file read once. Throws MeshError.
RigMeshes ReadRigMeshes(const rig::Bodies& bodies, const RenderView& view, const CameraPose& pose);

}  // namespace twin::vision
