#pragma once
// Shared by the point-cloud format tests: a small deterministic cloud, exact comparison, bytes.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "testing/data_paths.hpp"
#include "formats/color_cloud.hpp"

namespace texgrid::formats::testing {

/// Four points with colors, normals and intensity; values chosen to be exact in text and binary.
inline ColorCloud small_cloud(bool colors = true, bool normals = false, bool intensity = false) {
  ColorCloud c;
  c.points = {{0.f, 0.f, 0.f}, {1.5f, -2.25f, 3.f}, {0.1f, 0.2f, 0.3f}, {-100.f, 1e-5f, 12345.678f}};
  if (colors) c.colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {12, 34, 56}};
  if (normals) c.normals = {{0.f, 0.f, 1.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, {0.6f, 0.8f, 0.f}};
  if (intensity) c.intensity = {0.f, 0.5f, 100.f, -1.f};
  return c;
}

inline void expect_same_cloud(const ColorCloud& a, const ColorCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.colors.size(), b.colors.size());
  ASSERT_EQ(a.normals.size(), b.normals.size());
  ASSERT_EQ(a.intensity.size(), b.intensity.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.points[i], b.points[i]) << "point " << i;
    if (a.has_colors()) {
      EXPECT_EQ(a.colors[i], b.colors[i]) << "color " << i;
    }
    if (a.has_normals()) {
      EXPECT_EQ(a.normals[i], b.normals[i]) << "normal " << i;
    }
    if (a.has_intensity()) {
      EXPECT_EQ(a.intensity[i], b.intensity[i]) << "intensity " << i;
    }
  }
}

inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Raw bytes of a value in host (little-endian) order, reversed when `big_endian`.
template <class T>
std::string bytes_of(T v, bool big_endian = false) {
  std::string s(sizeof(T), '\0');
  std::memcpy(s.data(), &v, sizeof(T));
  if (big_endian) std::reverse(s.begin(), s.end());
  return s;
}

inline std::string golden_path(const std::string& name) { return texgrid::testing::test_data("golden/" + name).string(); }

/// Error text contains every fragment (file, place, field).
inline void expect_error_mentions(const std::string& message, std::initializer_list<const char*> fragments) {
  for (const char* f : fragments) EXPECT_NE(message.find(f), std::string::npos) << "'" << f << "' not in: " << message;
}

}  // namespace texgrid::formats::testing
