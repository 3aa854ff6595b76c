#include "sim/mesh_export.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <memory>

#include "formats/atomic_file.hpp"

namespace texgrid::sim {
namespace {

/// The triangles of one material as an assimp mesh (unshared vertices, vertex colors).
aiMesh* material_mesh(const render::TriangleMesh& mesh, const render::Material& material, std::uint32_t id,
                      const render::Lighting& lighting, unsigned material_slot) {
  std::vector<std::size_t> tris;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    if (mesh.material_ids[i] == id) tris.push_back(i);
  auto* out = new aiMesh();
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mMaterialIndex = material_slot;
  out->mName = aiString(material.name);
  out->mNumVertices = static_cast<unsigned>(3 * tris.size());
  out->mVertices = new aiVector3D[out->mNumVertices];
  out->mColors[0] = new aiColor4D[out->mNumVertices];
  out->mNumFaces = static_cast<unsigned>(tris.size());
  out->mFaces = new aiFace[out->mNumFaces];
  for (std::size_t f = 0; f < tris.size(); ++f) {
    aiFace& face = out->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) {
      const unsigned v = static_cast<unsigned>(3 * f + k);
      const int src = mesh.triangles[tris[f]][k];
      const Eigen::Vector3f& p = mesh.vertices[src];
      out->mVertices[v] = aiVector3D(p.x(), p.y(), p.z());
      const Eigen::Vector3f c = render::sample_texture(material.texture, mesh.uvs[src]).cwiseProduct(lighting.ambient) *
                                lighting.gain * 1.5f;
      out->mColors[0][v] = aiColor4D(std::min(c.x(), 1.0f), std::min(c.y(), 1.0f), std::min(c.z(), 1.0f), 1.0f);
      face.mIndices[k] = v;
    }
  }
  return out;
}

}  // namespace

Status write_world_glb(const std::filesystem::path& path, const render::TriangleMesh& mesh,
                       const std::vector<render::Material>& materials, const render::Lighting& lighting) {
  auto scene = std::make_unique<aiScene>();
  std::vector<aiMesh*> meshes;
  std::vector<aiMaterial*> out_materials;
  for (std::uint32_t id = 0; id < materials.size(); ++id) {
    if (std::find(mesh.material_ids.begin(), mesh.material_ids.end(), id) == mesh.material_ids.end()) continue;
    auto* m = new aiMaterial();
    const aiString name(materials[id].name);
    m->AddProperty(&name, AI_MATKEY_NAME);
    const Eigen::Vector3f base = materials[id].texture.color_a;
    const aiColor4D diffuse(base.x(), base.y(), base.z(), 1.0f);
    m->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
    meshes.push_back(material_mesh(mesh, materials[id], id, lighting, static_cast<unsigned>(out_materials.size())));
    out_materials.push_back(m);
  }
  if (meshes.empty()) return BadInput(fmt::format("{}: the world mesh is empty", path.string()));
  scene->mNumMeshes = static_cast<unsigned>(meshes.size());
  scene->mMeshes = new aiMesh*[meshes.size()];
  std::copy(meshes.begin(), meshes.end(), scene->mMeshes);
  scene->mNumMaterials = static_cast<unsigned>(out_materials.size());
  scene->mMaterials = new aiMaterial*[out_materials.size()];
  std::copy(out_materials.begin(), out_materials.end(), scene->mMaterials);
  scene->mRootNode = new aiNode("world");
  scene->mRootNode->mNumMeshes = scene->mNumMeshes;
  scene->mRootNode->mMeshes = new unsigned[scene->mNumMeshes];
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) scene->mRootNode->mMeshes[i] = i;
  return formats::write_path_atomic(path, [&](const std::filesystem::path& temp) -> Status {
    Assimp::Exporter exporter;
    if (exporter.Export(scene.get(), "glb2", temp.string()) != AI_SUCCESS)
      return BadInput(fmt::format("{}: assimp export failed: {}", path.string(), exporter.GetErrorString()));
    return {};
  });
}

}  // namespace texgrid::sim
