// Camera frames from bags: sensor_msgs/Image (rgb8, bgr8, rgba8, bgra8, mono8, 16UC1 / mono16 depth)
// and CompressedImage (JPEG, PNG), decoded with OpenCV and written as PNG.
#include <fmt/format.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "formats/atomic_file.hpp"
#include "formats/rosbag/bag_log.hpp"

namespace texgrid::formats::rosbag {
namespace {

Result<cv::Mat> raw_image(const BagImage& image) {
  struct Layout {
    const char* encoding;
    int type, channels, code;  ///< code: cv::cvtColor to BGR(A) / gray; -1 none
  };
  static const Layout kLayouts[] = {{"rgb8", CV_8UC3, 3, cv::COLOR_RGB2BGR}, {"bgr8", CV_8UC3, 3, -1},
                                    {"rgba8", CV_8UC4, 4, cv::COLOR_RGBA2BGRA}, {"bgra8", CV_8UC4, 4, -1},
                                    {"mono8", CV_8UC1, 1, -1}, {"8UC1", CV_8UC1, 1, -1},
                                    {"mono16", CV_16UC1, 1, -1}, {"16UC1", CV_16UC1, 1, -1}};
  const Layout* layout = nullptr;
  for (const auto& l : kLayouts)
    if (image.encoding == l.encoding) layout = &l;
  if (!layout) return BadInput(fmt::format("{}: image encoding '{}' is not read (rgb8, bgr8, rgba8, bgra8, mono8, 16UC1)", image.place, image.encoding));
  const std::size_t pixel = CV_ELEM_SIZE(layout->type);
  if (image.width == 0 || image.height == 0 || image.step < image.width * pixel ||
      std::uint64_t(image.step) * image.height > image.data.size())
    return BadInput(fmt::format("{}: image {} x {}, step {}: does not fit its {} bytes", image.place, image.width, image.height,
                                image.step, image.data.size()));
  cv::Mat view(int(image.height), int(image.width), layout->type, const_cast<std::uint8_t*>(image.data.data()), image.step);
  cv::Mat out;
  if (layout->code >= 0) cv::cvtColor(view, out, layout->code);
  else out = view.clone();
  if (out.depth() == CV_16U && image.big_endian) {  // PNG stores 16-bit big endian itself; swap to host order first
    out.forEach<std::uint16_t>([](std::uint16_t& v, const int*) { v = std::uint16_t((v >> 8) | (v << 8)); });
  }
  return out;
}

}  // namespace

Status write_bag_image(const BagImage& image, const std::filesystem::path& png) {
  cv::Mat mat;
  if (image.compressed) {
    try {
      mat = cv::imdecode(image.data, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
      return BadInput(fmt::format("{}: compressed image ({}): {}", image.place, image.encoding, e.what()));
    }
    if (mat.empty()) return BadInput(fmt::format("{}: compressed image ({}) does not decode as JPEG or PNG", image.place, image.encoding));
  } else {
    auto raw = raw_image(image);
    if (!raw) return raw.error();
    mat = std::move(raw).value();
  }
  return write_path_atomic(png, [&](const std::filesystem::path& temp) -> Status {
    try {
      if (cv::imwrite(temp.string(), mat)) return {};
    } catch (const cv::Exception&) {
    }
    return BadInput(fmt::format("{}: cannot write the PNG", png.string()));
  });
}

}  // namespace texgrid::formats::rosbag
