#include "render/material.hpp"

#include <algorithm>
#include <cmath>

namespace texgrid::render {
namespace {

/// Hash of a lattice point to [0, 1).
float lattice_value(std::uint64_t seed, std::int64_t ix, std::int64_t iy) {
  std::uint64_t h = seed * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(ix) * 0xBF58476D1CE4E5B9ull ^
                    static_cast<std::uint64_t>(iy) * 0x94D049BB133111EBull;
  h ^= h >> 31;
  h *= 0x7FB5D329728EA185ull;
  h ^= h >> 27;
  return static_cast<float>(h >> 40) / static_cast<float>(1ull << 24);
}

/// Bilinear value noise with smoothstep weights, in [0, 1).
float value_noise(std::uint64_t seed, float x, float y) {
  const float fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const float a = lattice_value(seed, ix, iy), b = lattice_value(seed, ix + 1, iy);
  const float c = lattice_value(seed, ix, iy + 1), d = lattice_value(seed, ix + 1, iy + 1);
  return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
}

Eigen::Vector3f sample_image(const Texture& t, const Eigen::Vector2f& uv) {
  const cv::Mat& img = *t.image;
  const float su = uv.x() / t.image_size_m.x(), sv = uv.y() / t.image_size_m.y();
  const float fu = su - std::floor(su), fv = sv - std::floor(sv);
  const int col = std::clamp(static_cast<int>(fu * img.cols), 0, img.cols - 1);
  const int row = std::clamp(static_cast<int>((1.0f - fv) * img.rows), 0, img.rows - 1);
  const cv::Vec3b bgr = img.at<cv::Vec3b>(row, col);
  return Eigen::Vector3f(bgr[2], bgr[1], bgr[0]) / 255.0f;
}

}  // namespace

Eigen::Vector3f sample_texture(const Texture& t, const Eigen::Vector2f& uv) {
  const float s = std::max(t.scale_m, 1e-6f);
  switch (t.kind) {
    case TextureKind::kSolid:
      return t.color_a;
    case TextureKind::kChecker: {
      const auto cell = static_cast<std::int64_t>(std::floor(uv.x() / s)) +
                        static_cast<std::int64_t>(std::floor(uv.y() / s));
      return (cell & 1) == 0 ? t.color_a : t.color_b;
    }
    case TextureKind::kStripes: {
      const float a = t.angle_deg * static_cast<float>(M_PI) / 180.0f;
      const float along = uv.x() * std::cos(a) + uv.y() * std::sin(a);
      return (static_cast<std::int64_t>(std::floor(along / s)) & 1) == 0 ? t.color_a : t.color_b;
    }
    case TextureKind::kNoise: {
      const float n = 0.65f * value_noise(t.seed, uv.x() / s, uv.y() / s) +
                      0.35f * value_noise(t.seed + 7, 3.0f * uv.x() / s, 3.0f * uv.y() / s);
      return t.color_a + (t.color_b - t.color_a) * n;
    }
    case TextureKind::kGradient: {
      const float w = std::clamp(uv.y() / s, 0.0f, 1.0f);
      return t.color_a + (t.color_b - t.color_a) * w;
    }
    case TextureKind::kImage:
      return t.image && !t.image->empty() ? sample_image(t, uv) : t.color_a;
  }
  return t.color_a;
}

}  // namespace texgrid::render
