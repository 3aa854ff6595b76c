// Mesh files: assimp for .obj/.glb/.stl (rendered into memory first, then written atomically),
// a small binary PLY writer for .ply.
#include "pipeline/mesh/mesh_io.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstring>
#include <map>
#include <memory>

#include "formats/atomic_file.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;
namespace {

using FileBuffers = std::map<std::string, std::string>;

/// An assimp output stream that appends into a string of FileBuffers.
class BufferStream : public Assimp::IOStream {
 public:
  explicit BufferStream(std::string& buffer) : buffer_(buffer) {}
  size_t Read(void*, size_t, size_t) override { return 0; }
  size_t Write(const void* data, size_t size, size_t count) override {
    const size_t n = size * count;
    if (position_ + n > buffer_.size()) buffer_.resize(position_ + n);
    std::memcpy(buffer_.data() + position_, data, n);
    position_ += n;
    return count;
  }
  aiReturn Seek(size_t offset, aiOrigin origin) override {
    const size_t base = origin == aiOrigin_SET ? 0 : (origin == aiOrigin_CUR ? position_ : buffer_.size());
    position_ = base + offset;  // past the end: zero-filled, as a file (the GLB writer skips its header first)
    if (position_ > buffer_.size()) buffer_.resize(position_);
    return aiReturn_SUCCESS;
  }
  size_t Tell() const override { return position_; }
  size_t FileSize() const override { return buffer_.size(); }
  void Flush() override {}

 private:
  std::string& buffer_;
  size_t position_ = 0;
};

/// Captures every file an exporter writes (the main file and e.g. the OBJ's .mtl) in memory, so
/// that texgrid writes them atomically under the names the exporter chose.
class BufferSystem : public Assimp::IOSystem {
 public:
  explicit BufferSystem(FileBuffers& files) : files_(files) {}
  bool Exists(const char* file) const override { return files_.count(file) != 0; }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (std::strchr(mode, 'w') == nullptr) return nullptr;  // exporters only write
    return new BufferStream(files_[file]);
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

 private:
  FileBuffers& files_;
};

/// A one-mesh, one-material assimp scene holding a copy of `mesh`. The scene owns its arrays.
std::unique_ptr<aiScene> make_scene(const ColoredMesh& mesh) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("texgrid");
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
  const aiString material_name("texgrid_voxels");
  scene->mMaterials[0]->AddProperty(&material_name, AI_MATKEY_NAME);
  const aiColor3D white(1.f, 1.f, 1.f);
  scene->mMaterials[0]->AddProperty(&white, 1, AI_MATKEY_COLOR_DIFFUSE);
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh*[1]{new aiMesh()};
  aiMesh& out = *scene->mMeshes[0];
  out.mName = "texgrid_mesh";
  out.mMaterialIndex = 0;
  out.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out.mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  out.mVertices = new aiVector3D[out.mNumVertices];
  for (unsigned i = 0; i < out.mNumVertices; ++i) {
    const auto& v = mesh.vertices[i];
    out.mVertices[i] = aiVector3D(v.x(), v.y(), v.z());
  }
  if (mesh.has_colors()) {
    out.mColors[0] = new aiColor4D[out.mNumVertices];
    for (unsigned i = 0; i < out.mNumVertices; ++i) {
      const auto& c = mesh.colors[i];
      out.mColors[0][i] = aiColor4D(c.r / 255.f, c.g / 255.f, c.b / 255.f, 1.f);
    }
  }
  out.mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  out.mFaces = new aiFace[out.mNumFaces];
  for (unsigned f = 0; f < out.mNumFaces; ++f) {
    const auto& t = mesh.triangles[f];
    out.mFaces[f].mNumIndices = 3;
    out.mFaces[f].mIndices = new unsigned[3]{static_cast<unsigned>(t[0]), static_cast<unsigned>(t[1]),
                                             static_cast<unsigned>(t[2])};
  }
  return scene;
}

Status write_with_assimp(const fs::path& path, const ColoredMesh& mesh, const char* format_id) {
  FileBuffers files;
  {
    Assimp::Exporter exporter;
    exporter.SetIOHandler(new BufferSystem(files));  // the exporter owns and deletes it
    const auto scene = make_scene(mesh);
    if (exporter.Export(scene.get(), format_id, path.string()) != AI_SUCCESS) {
      return BadInput(fmt::format("{}: assimp export ({}) failed: {}", path.string(), format_id,
                                  exporter.GetErrorString()));
    }
  }
  // Side files (.mtl) first, the main file last, so that the main file never names a missing one.
  const auto main_file = files.find(path.string());
  if (main_file == files.end()) return BadInput(fmt::format("{}: assimp wrote no such file", path.string()));
  for (const auto& [name, bytes] : files) {
    if (name == main_file->first) continue;
    if (auto st = formats::write_file_atomic(name, [&](std::ostream& os) { os << bytes; return Status(); }); !st) {
      return st;
    }
  }
  return formats::write_file_atomic(path, [&](std::ostream& os) { os << main_file->second; return Status(); });
}

template <class T>
void put(std::ostream& os, T value) {
  static_assert(std::endian::native == std::endian::little, "binary PLY writer assumes a little-endian host");
  os.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

Status write_binary_ply(std::ostream& os, const ColoredMesh& mesh) {
  os << "ply\nformat binary_little_endian 1.0\ncomment texgrid voxel mesh\n"
     << "element vertex " << mesh.vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (mesh.has_colors()) os << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  os << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    put(os, v.x()), put(os, v.y()), put(os, v.z());
    if (mesh.has_colors()) put(os, mesh.colors[i].r), put(os, mesh.colors[i].g), put(os, mesh.colors[i].b);
  }
  for (const auto& t : mesh.triangles) {
    put(os, std::uint8_t{3});
    put(os, std::int32_t{t[0]}), put(os, std::int32_t{t[1]}), put(os, std::int32_t{t[2]});
  }
  return {};
}

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

const std::vector<std::string>& mesh_extensions() {
  static const std::vector<std::string> extensions = {".ply", ".obj", ".glb", ".stl"};
  return extensions;
}

Status write_mesh(const fs::path& path, const ColoredMesh& mesh) {
  if (!mesh.valid()) return StageFailed(fmt::format("{}: refusing to write an invalid mesh (index or color count)", path.string()));
  const std::string ext = lower_extension(path);
  if (ext == ".ply") {
    return formats::write_file_atomic(path, [&](std::ostream& os) { return write_binary_ply(os, mesh); });
  }
  if (ext == ".obj") return write_with_assimp(path, mesh, "obj");
  if (ext == ".glb") return write_with_assimp(path, mesh, "glb2");
  if (ext == ".stl") return write_with_assimp(path, mesh, "stlb");
  return BadInput(fmt::format("{}: unknown mesh extension '{}' (use .ply, .obj, .glb or .stl)", path.string(), ext));
}

}  // namespace texgrid::pipeline
