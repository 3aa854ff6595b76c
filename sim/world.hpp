#pragma once
// A synthetic world: a floor plan of walls with door and window openings, furniture, posters,
// materials and lights, plus where the scanner stood and where the robot drove; a building stacks
// several such storeys on floor slabs with openings (a lift shaft). Read from YAML
// (world_yaml.hpp); turned into triangles by world_mesh.hpp.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "render/material.hpp"
#include "render/shading.hpp"

namespace texgrid::sim {

/// A hole in a wall, from `offset_m` to `offset_m + width_m` along it, `bottom_m` to `top_m` high.
/// With a `panel` material the hole is filled by a thin panel (a closed door, a glass pane).
struct Opening {
  double offset_m = 0.0;
  double width_m = 0.9;
  double bottom_m = 0.0;
  double top_m = 2.1;
  std::optional<std::string> panel;
};

struct Wall {
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::Zero();  ///< centre line [m]
  double thickness_m = 0.12;
  double height_m = 2.5;
  double base_m = 0.0;  ///< world z of the wall's foot (its storey's floor) [m]
  std::string material;
  std::vector<Opening> openings;
};

enum class FurnitureKind { kBox, kTable, kBookcase };

/// Every piece of furniture is a footprint rectangle on the floor (an obstacle for the robot).
struct Furniture {
  FurnitureKind kind = FurnitureKind::kBox;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Vector3d size{1.0, 1.0, 1.0};               ///< x, y (before yaw), height [m]
  double yaw_deg = 0.0;
  double base_m = 0.0;             ///< world z of the floor it stands on [m]
  std::string material;            ///< box: all faces; table: legs; bookcase: frame
  std::string top_material;        ///< table top (white in the paper); box top when set
  std::string underside_material;  ///< table underside (black in the paper)
  std::string front_material;      ///< bookcase front (the books), facing local -y
};

/// A flat picture on a wall, centred at `center` and facing `yaw_deg` (direction of its normal).
struct Poster {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector2d size{0.6, 0.9};                    ///< width, height [m]
  double yaw_deg = 0.0;
  std::string material;
};

struct ScannerStation {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< [m]
  double height_m = 1.5;                               ///< scanner centre above the floor
  double yaw_deg = 0.0;
  double floor_z_m = 0.0;                              ///< world z of that floor [m]
  std::size_t storey = 0;                              ///< index into World::storeys (0 without storeys)
};

/// An axis-aligned rectangle on the floor plane [m].
struct Rect {
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();
};

/// A horizontal floor slab: its top is a storey's floor, its underside the ceiling of the storey
/// below; `holes` (shafts, stairwells) go through it.
struct Slab {
  Rect outline;
  double top_m = 0.0;        ///< world z of the upper face [m]
  double thickness_m = 0.2;  ///< [m]
  std::vector<Rect> holes;
};

/// One storey of a building: its floor elevation, clear height and the robot's loop on it.
struct Storey {
  double elevation_m = 0.0;  ///< world z of the floor surface [m]
  double height_m = 3.0;     ///< floor to floor [m]
  std::vector<Eigen::Vector2d> waypoints;  ///< robot loop on this storey [m]
};

struct World {
  std::string name;
  std::map<std::string, std::size_t> material_index;  ///< name -> index into `materials`
  std::vector<render::Material> materials;
  std::string floor_material, ceiling_material;       ///< ceiling optional (empty = open sky)
  std::vector<Wall> walls;
  std::vector<Furniture> furniture;
  std::vector<Poster> posters;
  render::Lighting lighting;
  std::vector<ScannerStation> stations;
  std::vector<Eigen::Vector2d> waypoints;  ///< robot loop, driven in order and back to the first [m]
  std::vector<Storey> storeys;             ///< empty: one floor at z = 0 (walls, waypoints as above)
  std::vector<Slab> slabs;                 ///< with storeys: the floors and the roof (replace the floor/ceiling quads)

  /// Index of a material by name; the loader guarantees every name used exists.
  std::uint32_t material(const std::string& name) const {
    return static_cast<std::uint32_t>(material_index.at(name));
  }
};

}  // namespace texgrid::sim
