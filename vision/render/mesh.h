// Triangle meshes for the renderer (rig::MeshPlacement): OBJ and STL files read by
// Assimp in the module libtwin_mesh.so (mesh_assimp.cpp), which is opened on the first
// mesh, so that scenes without meshes never load it. Triangulated, with the file's
// node transforms applied, then scaled and offset into the body's frame.
#pragma once

#include <map>
#include <opencv2/core/matx.hpp>
#include <string>
#include <vector>

#include "engine/rig/bodies.h"

namespace twin::vision {

struct Mesh {
  // three vertices a triangle, x, y, z each, m; and the triangle's unit normal per vertex
  std::vector<float> xyz, normals;
  cv::Vec3d lo_m, hi_m;  // the bounds
  size_t triangles() const { return xyz.size() / 9; }
};

// Reads each distinct file once: placements of one file share its read. Read throws
// RenderError naming the file when it cannot be read, holds no triangle or more than
// kMaxMeshTriangles, and core::ModuleError when the module is not installed.
inline constexpr size_t kMaxMeshTriangles = 2'000'000;
class MeshReader {
 public:
  Mesh Read(const rig::MeshPlacement& placement);

 private:
  std::map<std::string, std::vector<float>> files_;  // the raw triangles by file
};

// the module's entry point: the raw triangles in the file's units, or false with `error`
using ReadMeshFn = bool(const std::string& file, std::vector<float>* xyz, std::string* error);
inline constexpr const char* kMeshModule = "libtwin_mesh.so";

}  // namespace twin::vision
