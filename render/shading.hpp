#pragma once
// What a hit looks like: texture x (ambient + point lights), with a global gain and offset.
// Kept apart from the scene so that any hit source (world mesh, voxel map) shades the same way.
#include <Eigen/Core>
#include <vector>

#include "formats/color_cloud.hpp"
#include "render/material.hpp"
#include "render/triangle_scene.hpp"

namespace texgrid::render {

struct PointLight {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();    ///< world frame [m]
  Eigen::Vector3f intensity{0.5f, 0.5f, 0.5f};           ///< linear RGB
  float range_m = 6.0f;  ///< distance at which the light falls to half: I / (1 + (d / range)^2) [m]
};

struct Lighting {
  Eigen::Vector3f ambient{0.5f, 0.5f, 0.5f};  ///< linear RGB, lights every surface equally
  std::vector<PointLight> points;
  float gain = 1.0f;    ///< global multiplier on the shaded color (a camera's exposure)
  float offset = 0.0f;  ///< global additive term, in [0, 1] color units
  Eigen::Vector3f background{0.0f, 0.0f, 0.0f};  ///< camera color where no surface is hit
};

/// Linear RGB in [0, 1] of a hit (Lambertian, no shadows). A miss shades as the background.
Eigen::Vector3f shade(const Hit& hit, const std::vector<Material>& materials, const Lighting& lighting);

/// [0, 1] linear RGB to 8-bit, clamped and rounded.
formats::Rgb to_rgb8(const Eigen::Vector3f& color);

}  // namespace texgrid::render
