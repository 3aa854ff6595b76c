#pragma once
// An Embree 3 scene built from a TriangleMesh, and batched ray casting against it. This is only
// geometry and intersection: what a hit looks like is shading.hpp's job, so the same casting serves
// world meshes (sim/) and voxel-map meshes (localization).
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "formats/status.hpp"
#include "render/material.hpp"
#include "render/triangle_mesh.hpp"

namespace texgrid::render {

struct Ray {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();     ///< world frame [m]
  Eigen::Vector3f direction = Eigen::Vector3f::UnitZ(); ///< unit length
  float t_near = 0.0f;                                  ///< [m]
  float t_far = std::numeric_limits<float>::infinity(); ///< [m]
};

inline constexpr std::uint32_t kNoHit = std::numeric_limits<std::uint32_t>::max();

struct Hit {
  float distance = std::numeric_limits<float>::infinity();  ///< along the ray [m]; inf = nothing hit
  Eigen::Vector3f position = Eigen::Vector3f::Zero();       ///< world frame [m]
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();         ///< unit, facing the ray's origin
  Eigen::Vector2f uv = Eigen::Vector2f::Zero();             ///< texture coordinates [m]
  std::uint32_t triangle = kNoHit;
  std::uint32_t geometry = kNoHit;
  std::uint32_t material = kNoHit;
  bool valid() const { return triangle != kNoHit; }
};

struct CastOptions {
  bool pass_transparent = true;  ///< rays go through `transparent` materials (glass)
  bool coherent = false;         ///< hint: neighbouring rays are similar (camera images)
  bool laser = false;            ///< a laser cast: transparent materials with `stops_laser` stop it
  bool texture_coordinates = true;  ///< fill Hit::uv (false: left zero, two fewer mesh reads per hit)
};

/// Move-only owner of an Embree device and scene. Thread-safe for concurrent `cast` calls.
class TriangleScene {
 public:
  /// Fails (kBadInput) on an empty mesh, out-of-range vertex or material ids, or an Embree error.
  static Result<TriangleScene> build(TriangleMesh mesh, std::vector<Material> materials);

  TriangleScene(TriangleScene&&) noexcept;
  TriangleScene& operator=(TriangleScene&&) noexcept;
  ~TriangleScene();

  /// Casts all rays (TBB in parallel over blocks of rays, Embree ray streams inside a block).
  /// `hits` must have rays.size() entries. Deterministic: hit i depends on ray i only.
  void cast(std::span<const Ray> rays, std::span<Hit> hits, const CastOptions& options = {}) const;
  std::vector<Hit> cast(std::span<const Ray> rays, const CastOptions& options = {}) const;

  const TriangleMesh& mesh() const;
  const std::vector<Material>& materials() const;
  const Material& material(const Hit& hit) const { return materials()[hit.material]; }

 private:
  struct Impl;
  explicit TriangleScene(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace texgrid::render
