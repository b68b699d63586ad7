#include "vision/render/rig_meshes.h"

#include <opencv2/imgproc.hpp>
#include <sstream>

namespace twin::vision {

MeshCost DrawCost(const Mesh& mesh, const RenderView& view, const CameraPose& pose) {
  const cv::Matx33d R_CW = pose.R_WC.t();
  const float w = static_cast<float>(view.width_px), h = static_cast<float>(view.height_px);
  const std::vector<cv::Point2f> image{{-0.5f, -0.5f}, {w - 0.5f, -0.5f}, {w - 0.5f, h - 0.5f}, {-0.5f, h - 0.5f}};
  double filled_px = 0;
  std::vector<cv::Point2f> triangle(3), within;
  for (size_t t = 0; t < mesh.xyz.size(); t += 9) {
    bool near = false;
    for (size_t k = 0; k < 3; ++k) {
      const float* p = &mesh.xyz[t + 3 * k];
      const ViewPoint seen = SeenAt(view, R_CW, pose.p_WC, {p[0], p[1], p[2]}, 0.0, 0.0);
      near = near || seen.depth_m < kNearPlane_m;
      triangle[k] = {static_cast<float>(seen.u_px), static_cast<float>(seen.v_px)};
    }
    if (near) {
      filled_px += static_cast<double>(w) * h;
      continue;
    }
    if (std::abs(cv::contourArea(triangle)) > 0) filled_px += cv::intersectConvexConvex(triangle, image, within);
  }
  return {mesh.triangles(), filled_px / (static_cast<double>(w) * h)};
}

namespace {

// the mesh that takes the rig over a bound, with what it costs and how to bring it within
void CheckBudget(const RigMeshes& meshes, const std::vector<MeshCost>& costs) {
  MeshCost total;
  for (const MeshCost& c : costs) total.triangles += c.triangles, total.fill_images += c.fill_images;
  const bool too_many = total.triangles > kMaxDrawnTriangles;
  if (!too_many && total.fill_images <= kMaxFillImages) return;
  size_t worst = 0;
  for (size_t i = 1; i < costs.size(); ++i) {
    const bool more = too_many ? costs[i].triangles > costs[worst].triangles
                               : costs[i].fill_images > costs[worst].fill_images;
    if (more) worst = i;
  }
  const int clutter_index = static_cast<int>(worst) - (meshes.cart ? 1 : 0);
  std::ostringstream what;
  if (too_many) {
    what << "the rig's meshes hold " << total.triangles << " triangles (this one " << costs[worst].triangles
         << "); every render draws them all, and a render draws at most " << kMaxDrawnTriangles
         << ": decimate the mesh (Blender's Decimate modifier, MeshLab's quadric edge collapse)";
  } else {
    what << std::fixed;
    what.precision(1);
    what << "the rig's meshes fill " << total.fill_images << " images' worth of pixels in each render (this one "
         << costs[worst].fill_images << "), more than " << kMaxFillImages
         << ": a mesh that covers the view many times over (triangles stacked on one another, or reaching the camera)";
  }
  throw MeshError(clutter_index, what.str());
}

}  // namespace

RigMeshes ReadRigMeshes(const rig::Bodies& bodies, const RenderView& view, const CameraPose& pose) {
  MeshReader reader;
  RigMeshes meshes;
  std::vector<MeshCost> costs;
  auto read = [&](const rig::MeshPlacement& placement, int clutter_index) {
    try {
      Mesh m = reader.Read(placement);
      costs.push_back(DrawCost(m, view, pose));
      return m;
    } catch (const RenderError& e) {
      throw MeshError(clutter_index, e.what());
    }
  };
  if (bodies.cart.mesh) meshes.cart = read(*bodies.cart.mesh, -1);
  for (size_t i = 0; i < bodies.clutter.size(); ++i)
    meshes.clutter.push_back(read(bodies.clutter[i].mesh, static_cast<int>(i)));
  CheckBudget(meshes, costs);
  return meshes;
}

}  // namespace twin::vision
