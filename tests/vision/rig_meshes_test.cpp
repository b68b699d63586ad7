// A rig's meshes (vision/render/rig_meshes.h): what a mesh costs a render against the
// pinhole's similar triangles, the bounds on the rig's triangles and fill, and each
// file read once.
#include "vision/render/rig_meshes.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace twin::vision {
namespace {

// a file of `n` copies of one triangle with corners a, b, c (m)
std::string TriangleFile(const std::string& name, int n, const cv::Vec3d& a, const cv::Vec3d& b, const cv::Vec3d& c) {
  const std::string file = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream out(file);
  for (const cv::Vec3d& p : {a, b, c}) out << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (int i = 0; i < n; ++i) out << "f 1 2 3\n";
  return file;
}

Mesh Placed(const std::string& file) { return MeshReader().Read({file, 1.0, {0, 0, 0}}); }

TEST(RigMeshes, ATrianglesFillIsItsAreaScaledByFocalLengthOverDepthSquared) {
  const CameraConfig cam;  // on the z axis at 1.45 m, looking along -z: z = const is fronto-parallel
  const RenderView view = RenderView::Native(cam);
  const CameraPose pose = LookAt(cam);
  const double z = -0.05, depth = cam.position_m[2] - z;
  // a right triangle of legs 0.1 m and 0.05 m about the optical axis
  const Mesh small = Placed(TriangleFile("twin-small.obj", 1, {0, 0.2, z}, {0.1, 0.2, z}, {0, 0.25, z}));
  const double area_px = 0.5 * 0.1 * 0.05 * std::pow(view.fx_px / depth, 2);
  const MeshCost cost = DrawCost(small, view, pose);
  EXPECT_EQ(cost.triangles, 1u);
  EXPECT_NEAR(cost.fill_images * view.width_px * view.height_px, area_px, 1e-3 * area_px);
  // far larger than the view: the view's pixels once; reaching behind the camera: once
  const Mesh huge = Placed(TriangleFile("twin-huge.obj", 3, {-50, -50, z}, {50, -50, z}, {0, 50, z}));
  EXPECT_NEAR(DrawCost(huge, view, pose).fill_images, 3.0, 1e-6);
  const Mesh through = Placed(TriangleFile("twin-through.obj", 1, {0, 0, -1}, {0.1, 0, 5}, {0, 0.1, 5}));
  EXPECT_EQ(DrawCost(through, view, pose).fill_images, 1.0);
  // in a plane through the camera: edge-on, no area
  const Mesh edge = Placed(TriangleFile("twin-edge.obj", 1, {0, 0.2, 0}, {0, 0.2, -0.1}, {0, 0.3, 0}));
  EXPECT_NEAR(DrawCost(edge, view, pose).fill_images, 0.0, 1e-6);
}

std::string MeshErrorOf(const rig::Bodies& bodies, int* index) {
  const CameraConfig cam;
  try {
    ReadRigMeshes(bodies, RenderView::Native(cam), LookAt(cam));
  } catch (const MeshError& e) {
    *index = e.clutter_index;
    return e.what();
  }
  return "";
}

TEST(RigMeshes, TheRigsTrianglesAndFillAreBoundedAtTheMeshThatCostsMost) {
  const double z = -0.15;  // between the rail and the wall
  const std::string covering = TriangleFile("twin-cover.obj", 1, {-50, -50, z}, {50, -50, z}, {0, 50, z});
  const std::string many = TriangleFile("twin-many.obj", static_cast<int>(kMaxDrawnTriangles) / 2 + 1,
                                        {0.3, 0.1, z}, {0.31, 0.1, z}, {0.3, 0.11, z});
  rig::Bodies g;
  for (int i = 0; i < static_cast<int>(kMaxFillImages) - 1; ++i) g.clutter.push_back({{covering, 1.0, {0, 0, 0}}, 0.5});
  int index = -2;
  EXPECT_EQ(MeshErrorOf(g, &index), "");  // 15 images' worth: within
  g.clutter.push_back({{covering, 1.0, {0, 0, 0}}, 0.5});
  g.clutter.push_back({{covering, 1.0, {0, 0, 0}}, 0.5});
  EXPECT_NE(MeshErrorOf(g, &index).find("the rig's meshes fill 17.0 images' worth of pixels"), std::string::npos)
      << MeshErrorOf(g, &index);
  EXPECT_EQ(index, 0);
  rig::Bodies h;
  h.clutter.push_back({{covering, 1.0, {0, 0, 0}}, 0.5});
  h.clutter.push_back({{many, 1.0, {0, 0, 0}}, 0.5});
  EXPECT_EQ(MeshErrorOf(h, &index), "");
  h.cart.mesh = rig::MeshPlacement{many, 1.0, {0, 0, 0}};
  const std::string what = MeshErrorOf(h, &index);
  EXPECT_NE(what.find("the rig's meshes hold 200003 triangles (this one 100001)"), std::string::npos) << what;
  EXPECT_EQ(index, -1);  // the cart's, the first of the two largest
}

TEST(RigMeshes, AFileIsReadOnceForAllItsPlacements) {
  const std::string file = TriangleFile("twin-once.obj", 1, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  MeshReader reader;
  const Mesh first = reader.Read({file, 1.0, {0, 0, 0}});
  std::filesystem::remove(file);
  const Mesh again = reader.Read({file, 2.0, {0.5, 0, 0}});  // the file is gone: the read is kept
  EXPECT_EQ(again.xyz[3], 2.5f);
  EXPECT_EQ(first.xyz[3], 1.0f);
  EXPECT_THROW(MeshReader().Read({file, 1.0, {0, 0, 0}}), RenderError);
}

}  // namespace
}  // namespace twin::vision
