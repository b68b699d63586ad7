#include "vision/render/mesh.h"

#include <cmath>
#include <filesystem>

#include "engine/core/module.h"
#include "vision/render/renderer.h"

namespace twin::vision {

Mesh MeshReader::Read(const rig::MeshPlacement& placement) {
  const std::string& file = placement.file;
  auto known = files_.find(file);
  if (known == files_.end()) {
    std::error_code ec;  // a symlink loop, say: the message, not a filesystem_error
    if (!std::filesystem::is_regular_file(file, ec)) throw RenderError(file + ": cannot open the file");
    static ReadMeshFn* const read = core::ModuleFunction<ReadMeshFn>(kMeshModule, "twin_read_mesh");
    std::vector<float> xyz;
    std::string error;
    if (!read(file, &xyz, &error)) throw RenderError(file + ": not a mesh Assimp can read (" + error + ")");
    if (xyz.empty()) throw RenderError(file + ": the mesh has no triangle");
    if (xyz.size() / 9 > kMaxMeshTriangles)
      throw RenderError(file + ": more than " + std::to_string(kMaxMeshTriangles) + " triangles");
    known = files_.emplace(file, std::move(xyz)).first;
  }
  Mesh m;
  m.xyz = known->second;
  const double s = placement.scale;
  const auto& o = placement.offset_m;
  m.lo_m = cv::Vec3d::all(HUGE_VAL), m.hi_m = cv::Vec3d::all(-HUGE_VAL);
  for (size_t i = 0; i < m.xyz.size(); i += 3) {
    for (int c = 0; c < 3; ++c) {
      const double v = s * m.xyz[i + c] + o[static_cast<size_t>(c)];
      if (!std::isfinite(v)) throw RenderError(file + ": a vertex is not a finite number");
      m.xyz[i + c] = static_cast<float>(v);
      m.lo_m[c] = std::min(m.lo_m[c], v), m.hi_m[c] = std::max(m.hi_m[c], v);
    }
  }
  // flat shading: each triangle's own normal (a degenerate one gets +z)
  m.normals.resize(m.xyz.size());
  for (size_t t = 0; t < m.xyz.size(); t += 9) {
    const cv::Vec3f a(&m.xyz[t]), b(&m.xyz[t + 3]), c(&m.xyz[t + 6]);
    cv::Vec3f n = (b - a).cross(c - a);
    const float len = static_cast<float>(cv::norm(n));
    n = len > 0 ? n / len : cv::Vec3f(0, 0, 1);
    for (int k = 0; k < 3; ++k)
      for (int c2 = 0; c2 < 3; ++c2) m.normals[t + 3 * static_cast<size_t>(k) + static_cast<size_t>(c2)] = n[c2];
  }
  return m;
}

}  // namespace twin::vision
