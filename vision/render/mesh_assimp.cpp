// The module libtwin_mesh.so (mesh.h): triangles of an OBJ or STL file through Assimp.
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <exception>
#include <string>
#include <vector>

#include "vision/render/mesh.h"

namespace {

// every triangle of the node and its children, with the nodes' transforms applied
void Collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, std::vector<float>* xyz) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines after triangulation
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D p = transform * mesh->mVertices[face.mIndices[k]];
        xyz->insert(xyz->end(), {p.x, p.y, p.z});
      }
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) Collect(scene, node->mChildren[c], transform, xyz);
}

}  // namespace

extern "C" bool twin_read_mesh(const std::string& file, std::vector<float>* xyz, std::string* error) {
  try {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(file, aiProcess_Triangulate | aiProcess_SortByPType);
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
      *error = importer.GetErrorString();
      return false;
    }
    xyz->clear();
    Collect(scene, scene->mRootNode, aiMatrix4x4(), xyz);
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
}
