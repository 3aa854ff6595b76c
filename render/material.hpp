#pragma once
// Surface materials of a triangle scene: a texture (procedural or image) plus the properties that
// sensors care about. Colors are linear RGB in [0, 1].
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace texgrid::render {

enum class TextureKind { kSolid, kChecker, kStripes, kNoise, kGradient, kImage };

/// A texture over a surface's (u, v) coordinates, which are metres in the surface plane.
struct Texture {
  TextureKind kind = TextureKind::kSolid;
  Eigen::Vector3f color_a{0.7f, 0.7f, 0.7f};  ///< main color
  Eigen::Vector3f color_b{0.3f, 0.3f, 0.3f};  ///< second color (checker, stripes, noise, gradient end)
  float scale_m = 0.5f;     ///< checker square / stripe period / noise feature / gradient length [m]
  float angle_deg = 0.0f;   ///< stripes: direction of the stripes' normal in the (u, v) plane [deg]
  std::uint64_t seed = 1;   ///< noise lattice seed
  std::shared_ptr<const cv::Mat> image;          ///< kImage: CV_8UC3 BGR, row 0 at the top
  Eigen::Vector2f image_size_m{1.0f, 1.0f};      ///< kImage: the image spans [0,w] x [0,h] in (u, v), repeated
};

struct Material {
  std::string name;
  Texture texture;
  float reflectance = 0.8f;  ///< laser intensity factor in [0, 1]
  float emission = 0.0f;     ///< self-lit fraction added to the shaded color (bright windows)
  bool no_return = false;    ///< lasers get no return from this surface (glass, absorbent)
  bool transparent = false;  ///< rays pass through it (glass): cameras and lasers see what is behind
  bool stops_laser = false;  ///< with `transparent`: laser casts stop here (and get no return) while
                             ///< cameras see through, e.g. glass doors onto a room no scan mapped
  bool one_sided = false;    ///< rays pass through it from behind (the side its triangles run clockwise)
};

/// The texture's color at (u, v) [m]; deterministic, no state.
Eigen::Vector3f sample_texture(const Texture& texture, const Eigen::Vector2f& uv_m);

}  // namespace texgrid::render
