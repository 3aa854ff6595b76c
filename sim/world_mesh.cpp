#include "sim/world_mesh.hpp"

#include <algorithm>
#include <cmath>

#include "sim/wall_pieces.hpp"

namespace texgrid::sim {
namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;

constexpr float kPanelThicknessM = 0.02f;
constexpr float kTableTopM = 0.04f;  // table top slab thickness
constexpr float kLegM = 0.05f;       // table leg side

Eigen::Matrix3f yaw_frame(double yaw_rad) {
  return Eigen::AngleAxisf(static_cast<float>(yaw_rad), Vector3f::UnitZ()).toRotationMatrix();
}

std::array<std::uint32_t, 6> all_faces(std::uint32_t m) { return {m, m, m, m, m, m}; }

void add_wall(const World& world, const Wall& wall, render::TriangleMesh& mesh) {
  const Eigen::Vector2d d = wall.to - wall.from;
  const double length = d.norm();
  if (length <= 0.0) return;
  const Eigen::Matrix3f R = yaw_frame(std::atan2(d.y(), d.x()));
  const Vector3f from(static_cast<float>(wall.from.x()), static_cast<float>(wall.from.y()),
                      static_cast<float>(wall.base_m));
  const float half_t = 0.5f * static_cast<float>(wall.thickness_m);
  for (const WallPiece& p : wall_pieces(wall)) {
    // Solid pieces at the wall's ends reach half a thickness beyond them so that corners close.
    const float begin = static_cast<float>(p.begin_m) - (!p.is_panel && p.begin_m <= 0.0 ? half_t : 0.0f);
    const float end = static_cast<float>(p.end_m) + (!p.is_panel && p.end_m >= length ? half_t : 0.0f);
    const Vector3f center = from + R.col(0) * (0.5f * (begin + end)) +
                            Vector3f::UnitZ() * static_cast<float>(0.5 * (p.bottom_m + p.top_m));
    const Vector3f half(0.5f * (end - begin), p.is_panel ? 0.5f * kPanelThicknessM : half_t,
                        static_cast<float>(0.5 * (p.top_m - p.bottom_m)));
    mesh.add_box(center, half, R, all_faces(world.material(p.material)), from);
  }
}

void add_furniture(const World& world, const Furniture& f, render::TriangleMesh& mesh) {
  const Eigen::Matrix3f R = yaw_frame(f.yaw_deg * M_PI / 180.0);
  const Vector3f size = f.size.cast<float>();
  const Vector3f base(static_cast<float>(f.center.x()), static_cast<float>(f.center.y()), static_cast<float>(f.base_m));
  const std::uint32_t body = world.material(f.material);
  if (f.kind == FurnitureKind::kTable) {
    const std::uint32_t top = world.material(f.top_material), under = world.material(f.underside_material);
    const Vector3f slab_center = base + Vector3f::UnitZ() * (size.z() - 0.5f * kTableTopM);
    mesh.add_box(slab_center, Vector3f(0.5f * size.x(), 0.5f * size.y(), 0.5f * kTableTopM), R,
                 {top, top, top, top, under, top}, slab_center - R * (0.5f * size));
    const float leg_h = size.z() - kTableTopM;
    for (int sx : {-1, 1}) {
      for (int sy : {-1, 1}) {
        const Vector3f offset(sx * (0.5f * size.x() - kLegM), sy * (0.5f * size.y() - kLegM), 0.5f * leg_h);
        const Vector3f leg_center = base + R * offset;
        mesh.add_box(leg_center, Vector3f(0.5f * kLegM, 0.5f * kLegM, 0.5f * leg_h), R, all_faces(body), base);
      }
    }
    return;
  }
  std::array<std::uint32_t, 6> faces = all_faces(body);
  if (!f.top_material.empty()) faces[5] = world.material(f.top_material);
  if (f.kind == FurnitureKind::kBookcase && !f.front_material.empty()) faces[2] = world.material(f.front_material);
  const Vector3f center = base + Vector3f::UnitZ() * (0.5f * size.z());
  mesh.add_box(center, 0.5f * size, R, faces, center - R * (0.5f * size));
}

void add_poster(const World& world, const Poster& poster, render::TriangleMesh& mesh) {
  const float yaw = static_cast<float>(poster.yaw_deg * M_PI / 180.0);
  const Vector3f n(std::cos(yaw), std::sin(yaw), 0.0f);
  const Vector3f right = (-n).cross(Vector3f::UnitZ());
  const Vector3f c = poster.center.cast<float>();
  const float w = static_cast<float>(poster.size.x()), h = static_cast<float>(poster.size.y());
  const Vector3f hr = 0.5f * w * right, hu = 0.5f * h * Vector3f::UnitZ();
  mesh.add_quad({c - hr - hu, c + hr - hu, c + hr + hu, c - hr + hu},
                {Vector2f(0, 0), Vector2f(w, 0), Vector2f(w, h), Vector2f(0, h)}, world.material(poster.material));
}

/// The slab as boxes: its outline cut along every hole edge into cells, the cells outside holes kept.
void add_slab(const World& world, const Slab& slab, render::TriangleMesh& mesh) {
  std::vector<double> xs = {slab.outline.min.x(), slab.outline.max.x()}, ys = {slab.outline.min.y(), slab.outline.max.y()};
  for (const Rect& h : slab.holes) {
    for (const double x : {h.min.x(), h.max.x()})
      if (x > xs[0] && x < xs[1]) xs.push_back(x);
    for (const double y : {h.min.y(), h.max.y()})
      if (y > ys[0] && y < ys[1]) ys.push_back(y);
  }
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  const std::uint32_t top = world.material(world.floor_material);
  const std::uint32_t under = world.ceiling_material.empty() ? top : world.material(world.ceiling_material);
  const float z = static_cast<float>(slab.top_m - 0.5 * slab.thickness_m);
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
      if (xs[i + 1] - xs[i] < 1e-9 || ys[j + 1] - ys[j] < 1e-9) continue;
      const Eigen::Vector2d mid(0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1]));
      const bool in_hole = std::any_of(slab.holes.begin(), slab.holes.end(), [&](const Rect& h) {
        return mid.x() > h.min.x() && mid.x() < h.max.x() && mid.y() > h.min.y() && mid.y() < h.max.y();
      });
      if (in_hole) continue;
      const Vector3f half(static_cast<float>(0.5 * (xs[i + 1] - xs[i])), static_cast<float>(0.5 * (ys[j + 1] - ys[j])),
                          static_cast<float>(0.5 * slab.thickness_m));
      mesh.add_box(Vector3f(static_cast<float>(mid.x()), static_cast<float>(mid.y()), z), half,
                   Eigen::Matrix3f::Identity(), {top, top, top, top, under, top}, Vector3f::Zero());
    }
  }
}

}  // namespace

Eigen::Vector4d floor_bounds(const World& world) {
  Eigen::Vector4d b(1e9, 1e9, -1e9, -1e9);
  for (const Wall& w : world.walls) {
    for (const Eigen::Vector2d& p : {w.from, w.to}) {
      b[0] = std::min(b[0], p.x() - w.thickness_m);
      b[1] = std::min(b[1], p.y() - w.thickness_m);
      b[2] = std::max(b[2], p.x() + w.thickness_m);
      b[3] = std::max(b[3], p.y() + w.thickness_m);
    }
  }
  return world.walls.empty() ? Eigen::Vector4d(-5, -5, 5, 5) : b;
}

render::TriangleMesh build_world_mesh(const World& world) {
  render::TriangleMesh mesh;
  for (const Slab& slab : world.slabs) add_slab(world, slab, mesh);
  const Eigen::Vector4f b = floor_bounds(world).cast<float>();
  const std::array<Vector2f, 4> uv = {Vector2f(b[0], b[1]), Vector2f(b[2], b[1]), Vector2f(b[2], b[3]),
                                      Vector2f(b[0], b[3])};
  if (world.slabs.empty()) {
    mesh.add_quad({Vector3f(b[0], b[1], 0), Vector3f(b[2], b[1], 0), Vector3f(b[2], b[3], 0), Vector3f(b[0], b[3], 0)},
                  uv, world.material(world.floor_material));
  }
  if (world.slabs.empty() && !world.ceiling_material.empty()) {
    float z = 0.0f;
    for (const Wall& w : world.walls) z = std::max(z, static_cast<float>(w.height_m));
    mesh.add_quad({Vector3f(b[0], b[1], z), Vector3f(b[0], b[3], z), Vector3f(b[2], b[3], z), Vector3f(b[2], b[1], z)},
                  {uv[0], uv[3], uv[2], uv[1]}, world.material(world.ceiling_material));
  }
  for (const Wall& wall : world.walls) add_wall(world, wall, mesh);
  for (const Furniture& f : world.furniture) add_furniture(world, f, mesh);
  for (const Poster& p : world.posters) add_poster(world, p, mesh);
  return mesh;
}

}  // namespace texgrid::sim
