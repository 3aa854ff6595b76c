// Image files through OpenCV's codecs: gray images of any format OpenCV reads (the map_server
// reader, map_server_reader.cpp, reads a map's image with them).
#include "formats/image_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "formats/grid2d.hpp"

namespace texgrid::formats {

Result<GrayImage> read_gray_image(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".pgm") {
    std::ifstream in(path, std::ios::binary);
    if (!in) return BadInput(fmt::format("{}: cannot open (missing or unreadable)", path.string()));
    return read_pgm(in, path.string());
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return BadInput(fmt::format("{}: no such image file", path.string()));
  cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) return BadInput(fmt::format("{}: OpenCV cannot decode this image", path.string()));
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U) return BadInput(fmt::format("{}: unsupported image depth (expected 8 or 16 bit)", path.string()));
  GrayImage image;
  image.width = m.cols;
  image.height = m.rows;
  image.pixels.resize(static_cast<std::size_t>(m.cols) * m.rows);
  const int ch = m.channels();
  const int color_ch = (ch == 2 || ch == 4) ? ch - 1 : ch;  // last channel of 2/4 is alpha
  if (color_ch != ch) image.alpha.resize(image.pixels.size());
  for (int r = 0; r < m.rows; ++r) {
    const std::uint8_t* row = m.ptr<std::uint8_t>(r);
    for (int c = 0; c < m.cols; ++c) {
      const std::uint8_t* p = row + static_cast<std::size_t>(c) * ch;
      int sum = 0;
      for (int k = 0; k < color_ch; ++k) sum += p[k];
      const std::size_t i = static_cast<std::size_t>(r) * m.cols + c;
      image.pixels[i] = static_cast<std::uint8_t>((sum + color_ch / 2) / color_ch);
      if (!image.alpha.empty()) image.alpha[i] = p[ch - 1];
    }
  }
  return image;
}

}  // namespace texgrid::formats
