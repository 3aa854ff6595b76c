#include "render/shading.hpp"

#include <algorithm>
#include <cmath>

namespace texgrid::render {

Eigen::Vector3f shade(const Hit& hit, const std::vector<Material>& materials, const Lighting& lighting) {
  if (!hit.valid()) return lighting.background;
  const Material& material = materials[hit.material];
  const Eigen::Vector3f albedo = sample_texture(material.texture, hit.uv);
  Eigen::Vector3f light = lighting.ambient;
  for (const PointLight& p : lighting.points) {
    Eigen::Vector3f to_light = p.position - hit.position;
    const float d = to_light.norm();
    if (d < 1e-6f) continue;
    to_light /= d;
    const float lambert = std::max(0.0f, hit.normal.dot(to_light));
    const float falloff = 1.0f / (1.0f + (d / p.range_m) * (d / p.range_m));
    light += p.intensity * (lambert * falloff);
  }
  const Eigen::Vector3f lit = albedo.cwiseProduct(light) + material.emission * albedo;
  return (lighting.gain * lit).array() + lighting.offset;
}

formats::Rgb to_rgb8(const Eigen::Vector3f& color) {
  auto channel = [](float c) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
  };
  return {channel(color.x()), channel(color.y()), channel(color.z())};
}

}  // namespace texgrid::render
