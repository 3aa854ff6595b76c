#include "render/triangle_scene.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace texgrid::render {
namespace {

constexpr std::size_t kBlock = 256;  // rays per Embree stream call

/// Our context extension: Embree hands the context pointer back to the filter function.
struct CastContext {
  RTCIntersectContext rtc;  // must stay the first member
  bool pass_transparent = true;
  bool laser = false;
};

// Per-triangle see-through flags, plus a bit for one-sided triangles.
constexpr std::uint8_t kOpaque = 0, kSeeThrough = 1, kSeeThroughStopsLaser = 2, kOneSided = 4;

/// What a hit needs of its triangle, side by side: the filter's read of the flags brings the
/// material into cache for fill_hit (on large voxel maps these reads are cache misses).
struct TriangleRecord {
  std::uint32_t material = 0;
  std::uint8_t flags = kOpaque;
};

/// Rejects hits on transparent triangles, and on one-sided triangles from behind, so that
/// traversal continues behind them.
void transparent_filter(const RTCFilterFunctionNArguments* args) {
  const auto* context = reinterpret_cast<const CastContext*>(args->context);
  const auto* records = static_cast<const TriangleRecord*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const std::uint8_t f = records[RTCHitN_primID(args->hit, args->N, i)].flags;
    const std::uint8_t see = f & 3;
    bool passes = context->pass_transparent && (see == kSeeThrough || (see == kSeeThroughStopsLaser && !context->laser));
    if ((f & kOneSided) != 0) {
      // Embree's Ng points to the side from which the triangle runs counter-clockwise (its
      // front): a ray travelling along Ng arrives from behind.
      const float dot = RTCRayN_dir_x(args->ray, args->N, i) * RTCHitN_Ng_x(args->hit, args->N, i) +
                        RTCRayN_dir_y(args->ray, args->N, i) * RTCHitN_Ng_y(args->hit, args->N, i) +
                        RTCRayN_dir_z(args->ray, args->N, i) * RTCHitN_Ng_z(args->hit, args->N, i);
      passes = passes || dot > 0.0f;
    }
    if (passes) args->valid[i] = 0;
  }
}

}  // namespace

struct TriangleScene::Impl {
  TriangleMesh mesh;
  std::vector<Material> materials;
  std::vector<TriangleRecord> records;  // per triangle
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  Status commit();
  void fill_hit(const RTCRayHit& rh, bool texture_coordinates, Hit& hit) const;
};

Status TriangleScene::Impl::commit() {
  device = rtcNewDevice(nullptr);
  if (!device) return BadInput(fmt::format("embree: cannot create a device (error {})", int(rtcGetDeviceError(nullptr))));
  scene = rtcNewScene(device);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.vertices[i][k];
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  records.resize(mesh.triangles.size());
  bool any_transparent = false;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Material& m = materials[mesh.material_ids[i]];
    records[i].material = mesh.material_ids[i];
    records[i].flags = !m.transparent ? kOpaque : (m.stops_laser ? kSeeThroughStopsLaser : kSeeThrough);
    if (m.one_sided) records[i].flags |= kOneSided;
    any_transparent = any_transparent || records[i].flags != kOpaque;
  }
  if (any_transparent) {
    rtcSetGeometryUserData(geom, records.data());
    rtcSetGeometryIntersectFilterFunction(geom, transparent_filter);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) return BadInput(fmt::format("embree: scene build failed (error {})", int(err)));
  return {};
}

void TriangleScene::Impl::fill_hit(const RTCRayHit& rh, bool texture_coordinates, Hit& hit) const {
  hit = Hit{};
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return;
  hit.triangle = rh.hit.primID;
  hit.geometry = rh.hit.geomID;
  hit.material = records[rh.hit.primID].material;
  hit.distance = rh.ray.tfar;
  const Eigen::Vector3f dir(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  hit.position = Eigen::Vector3f(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z) + rh.ray.tfar * dir;
  Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  n.normalize();
  hit.normal = n.dot(dir) > 0.0f ? Eigen::Vector3f(-n) : n;
  if (!texture_coordinates) return;
  const Eigen::Vector3i& tri = mesh.triangles[rh.hit.primID];
  const float u = rh.hit.u, w = rh.hit.v;
  hit.uv = (1.0f - u - w) * mesh.uvs[tri[0]] + u * mesh.uvs[tri[1]] + w * mesh.uvs[tri[2]];
}

Result<TriangleScene> TriangleScene::build(TriangleMesh mesh, std::vector<Material> materials) {
  if (mesh.triangles.empty()) return BadInput("triangle scene: the mesh has no triangles");
  if (mesh.material_ids.size() != mesh.triangles.size() || mesh.uvs.size() != mesh.vertices.size())
    return BadInput("triangle scene: material ids or texture coordinates do not match the mesh");
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (mesh.material_ids[i] >= materials.size())
      return BadInput(fmt::format("triangle scene: triangle {} has material {} of {}", i, mesh.material_ids[i],
                                  materials.size()));
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[i][k] < 0 || std::size_t(mesh.triangles[i][k]) >= mesh.vertices.size())
        return BadInput(fmt::format("triangle scene: triangle {} has vertex index out of range", i));
  }
  auto impl = std::make_unique<Impl>();
  impl->mesh = std::move(mesh);
  impl->materials = std::move(materials);
  if (Status s = impl->commit(); !s.ok()) return s.error();
  return TriangleScene(std::move(impl));
}

TriangleScene::TriangleScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TriangleScene::TriangleScene(TriangleScene&&) noexcept = default;
TriangleScene& TriangleScene::operator=(TriangleScene&&) noexcept = default;
TriangleScene::~TriangleScene() = default;

const TriangleMesh& TriangleScene::mesh() const { return impl_->mesh; }
const std::vector<Material>& TriangleScene::materials() const { return impl_->materials; }

void TriangleScene::cast(std::span<const Ray> rays, std::span<Hit> hits, const CastOptions& options) const {
  const Impl& impl = *impl_;
  const std::size_t num_blocks = (rays.size() + kBlock - 1) / kBlock;
  tbb::parallel_for(std::size_t{0}, num_blocks, [&](std::size_t block) {
    std::array<RTCRayHit, kBlock> buffer;
    const std::size_t begin = block * kBlock;
    const std::size_t n = std::min(kBlock, rays.size() - begin);
    for (std::size_t i = 0; i < n; ++i) {
      const Ray& r = rays[begin + i];
      RTCRayHit& rh = buffer[i];
      rh.ray.org_x = r.origin.x(), rh.ray.org_y = r.origin.y(), rh.ray.org_z = r.origin.z();
      rh.ray.dir_x = r.direction.x(), rh.ray.dir_y = r.direction.y(), rh.ray.dir_z = r.direction.z();
      rh.ray.tnear = r.t_near;
      rh.ray.tfar = r.t_far;
      rh.ray.time = 0.0f;
      rh.ray.mask = 0xFFFFFFFFu;
      rh.ray.id = static_cast<unsigned>(i);
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    CastContext context;
    rtcInitIntersectContext(&context.rtc);
    context.rtc.flags = options.coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    context.pass_transparent = options.pass_transparent;
    context.laser = options.laser;
    rtcIntersect1M(impl.scene, &context.rtc, buffer.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
    for (std::size_t i = 0; i < n; ++i) impl.fill_hit(buffer[i], options.texture_coordinates, hits[begin + i]);
  });
}

std::vector<Hit> TriangleScene::cast(std::span<const Ray> rays, const CastOptions& options) const {
  std::vector<Hit> hits(rays.size());
  cast(rays, hits, options);
  return hits;
}

}  // namespace texgrid::render
