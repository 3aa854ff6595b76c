// PGM (P5/P2) by hand.
#include "formats/pgm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace texgrid::formats {
namespace {

constexpr long long kMaxPixels = 1LL << 30;  // refuse headers announcing more (no blind allocation)

/// Skips whitespace and `#` comments, then reads one header token.
bool next_header_token(std::istream& in, std::string& token) {
  token.clear();
  int c = in.get();
  while (c != EOF) {
    if (c == '#') {
      while (c != EOF && c != '\n' && c != '\r') c = in.get();
    } else if (std::isspace(c)) {
      c = in.get();
    } else {
      break;
    }
  }
  while (c != EOF && !std::isspace(c) && c != '#') {
    token.push_back(static_cast<char>(c));
    c = in.get();
  }
  if (c == '#') in.unget();
  return !token.empty();
}

Result<long long> header_number(std::istream& in, const std::string& source, const char* what) {
  const auto offset = static_cast<long long>(in.tellg());
  std::string token;
  if (!next_header_token(in, token))
    return BadInput(fmt::format("{}: byte {}: PGM header ends before the {}", source, offset, what));
  long long v = 0;
  if (!std::all_of(token.begin(), token.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }) ||
      token.size() > 12)
    return BadInput(fmt::format("{}: byte {}: PGM {} '{}' is not a positive integer", source, offset, what, token));
  v = std::stoll(token);
  return v;
}

/// Where the stream stands, also once the header has run into the end of the file.
long long byte_offset(std::istream& in) {
  if (!in.eof()) return static_cast<long long>(in.tellg());
  in.clear();
  in.seekg(0, std::ios::end);
  return static_cast<long long>(in.tellg());
}

/// Bytes left in a seekable stream, or -1 when unknown.
long long remaining_bytes(std::istream& in) {
  if (in.eof()) return 0;  // the header ran to the end of the file (tellg would answer -1: "unknown")
  const auto here = in.tellg();
  if (here < 0) return -1;
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  return end < 0 ? -1 : static_cast<long long>(end - here);
}

Status read_p5_body(std::istream& in, const std::string& source, long long maxval, std::vector<std::uint8_t>& pixels) {
  const std::size_t n = pixels.size();
  const std::size_t bytes_per = maxval > 255 ? 2 : 1;
  const auto body_start = static_cast<long long>(in.tellg());
  std::vector<unsigned char> raw(n * bytes_per);
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
  if (static_cast<std::size_t>(in.gcount()) != raw.size())
    return BadInput(fmt::format("{}: truncated PGM: expected {} bytes of pixels from byte {}, found {}", source, raw.size(),
                                body_start, in.gcount()));
  for (std::size_t i = 0; i < n; ++i) {
    const long long v = bytes_per == 2 ? (raw[2 * i] << 8) | raw[2 * i + 1] : raw[i];
    if (v > maxval) return BadInput(fmt::format("{}: pixel {} = {} exceeds maxval {}", source, i, v, maxval));
    pixels[i] = static_cast<std::uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval);
  }
  return {};
}

Status read_p2_body(std::istream& in, const std::string& source, long long maxval, std::vector<std::uint8_t>& pixels) {
  std::string token;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (!next_header_token(in, token))
      return BadInput(fmt::format("{}: truncated PGM: expected {} samples, found {}", source, pixels.size(), i));
    const bool digits = std::all_of(token.begin(), token.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); });
    const long long v = digits && token.size() <= 6 ? std::stoll(token) : -1;
    if (v < 0 || v > maxval)
      return BadInput(fmt::format("{}: sample {}: '{}' is not an integer in 0..{}", source, i, token, maxval));
    pixels[i] = static_cast<std::uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval);
  }
  return {};
}

}  // namespace

Result<GrayImage> read_pgm(std::istream& in, const std::string& source) {
  std::string magic;
  if (!next_header_token(in, magic)) return BadInput(fmt::format("{}: empty file, expected a PGM header", source));
  if (magic != "P5" && magic != "P2")
    return BadInput(fmt::format("{}: byte 0: not a PGM (magic '{}', expected P5 or P2)", source, magic.substr(0, 8)));
  auto width = header_number(in, source, "width");
  if (!width) return width.error();
  auto height = header_number(in, source, "height");
  if (!height) return height.error();
  auto maxval = header_number(in, source, "maxval");
  if (!maxval) return maxval.error();
  if (*width < 1 || *height < 1 || *width > kMaxPixels / *height)  // no overflow: each is < 10^12
    return BadInput(fmt::format("{}: PGM size {} x {} is empty or too large", source, *width, *height));
  if (*maxval < 1 || *maxval > 65535) return BadInput(fmt::format("{}: PGM maxval {} not in 1..65535", source, *maxval));
  // exactly one whitespace byte separates the header from a P5 body; next_header_token consumed it.
  // Check the body can hold the announced pixels before allocating for them.
  const long long n = *width * *height;
  const long long needed = magic == "P5" ? n * (*maxval > 255 ? 2 : 1) : 2 * n - 1;
  const long long left = remaining_bytes(in);
  if (left >= 0 && left < needed)
    return BadInput(fmt::format("{}: truncated PGM: {} x {} needs at least {} bytes of pixels from byte {}, the file has {}",
                                source, *width, *height, needed, byte_offset(in), left));
  GrayImage image;
  image.width = static_cast<int>(*width);
  image.height = static_cast<int>(*height);
  image.pixels.resize(static_cast<std::size_t>(*width * *height));
  Status st = magic == "P5" ? read_p5_body(in, source, *maxval, image.pixels) : read_p2_body(in, source, *maxval, image.pixels);
  if (!st) return st.error();
  return image;
}

void write_pgm(std::ostream& out, const GrayImage& image) {
  out << "P5\n# texgrid\n" << image.width << " " << image.height << "\n255\n";
  out.write(reinterpret_cast<const char*>(image.pixels.data()), static_cast<std::streamsize>(image.pixels.size()));
}

}  // namespace texgrid::formats
