// Color agreement of an aligned pair (pipeline/register/color_agreement.hpp): a site whose two
// halves look alike in geometry under a half turn but differ in color.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "pipeline/register/color_agreement.hpp"
#include "testing/register_fixtures.hpp"

namespace texgrid {
namespace {
using formats::Pose3;

/// A 10 x 6 m floor and walls, symmetric under a half turn about (5, 3), red on the west half
/// and green on the east (2 cm noise in color, brightness `offset` added).
formats::ColorCloud two_tone_room(int offset, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> noise(-5, 5);
  formats::ColorCloud c;
  const auto add = [&](float x, float y, float z) {
    c.points.emplace_back(x, y, z);
    const bool west = x < 5.0F;
    const auto ch = [&](int v) { return static_cast<std::uint8_t>(std::clamp(v + offset + noise(rng), 0, 255)); };
    c.colors.push_back(west ? formats::Rgb{ch(200), ch(40), ch(40)} : formats::Rgb{ch(40), ch(200), ch(40)});
  };
  for (float x = 0; x <= 10.0F; x += 0.1F)
    for (float y = 0; y <= 6.0F; y += 0.1F) add(x, y, 0.0F);
  for (float x = 0; x <= 10.0F; x += 0.1F)
    for (float z = 0; z <= 2.0F; z += 0.1F) add(x, 0.0F, z), add(x, 6.0F, z);
  return c;
}

TEST(ColorAgreement, AHalfTurnOfALookAlikeSiteDisagreesInColor) {
  const auto target = two_tone_room(0, 1), source = two_tone_room(30, 2);  // another exposure
  Pose3 half_turn = Pose3::Identity();  // maps the room onto itself in geometry
  half_turn.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  half_turn.translation() = Eigen::Vector3d(10.0, 6.0, 0.0);
  const double right = pipeline::color_disagreement(target, source, Pose3::Identity(), 0.08);
  const double mirrored = pipeline::color_disagreement(target, source, half_turn, 0.08);
  EXPECT_GE(right, 0.0);
  EXPECT_LT(right, 8.0);  // the noise, not the exposure offset
  EXPECT_GT(mirrored, 30.0);  // red against green: 46 in luminance
  formats::ColorCloud gray = target;
  gray.colors.clear();
  EXPECT_LT(pipeline::color_disagreement(gray, source, Pose3::Identity(), 0.08), 0.0);  // no color: not measured
}

}  // namespace
}  // namespace texgrid
