// zstd (libzstd), lz4 frames (liblz4's LZ4F API) and bz2 (libbz2), one-shot into a buffer of the size
// the container states.
#include "formats/rosbag/decompress.hpp"

#include <bzlib.h>
#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

#include <climits>

namespace texgrid::formats::rosbag {
namespace {

// A stated size this far beyond the compressed bytes is a damaged header, not a real chunk; refusing
// it keeps a corrupted length from allocating gigabytes.
constexpr std::uint64_t kMaxRatio = 10000, kSlack = 1u << 20;

Result<std::vector<std::uint8_t>> unzstd(std::span<const std::uint8_t> in, std::vector<std::uint8_t> out) {
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
  if (ZSTD_isError(n)) return BadInput(fmt::format("zstd: {}", ZSTD_getErrorName(n)));
  if (n != out.size()) return BadInput(fmt::format("zstd: {} bytes decompressed, {} stated", n, out.size()));
  return out;
}

Result<std::vector<std::uint8_t>> unlz4(std::span<const std::uint8_t> in, std::vector<std::uint8_t> out) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return BadInput("lz4: cannot create a context");
  std::size_t in_pos = 0, out_pos = 0, hint = 1;
  while (hint != 0 && in_pos < in.size()) {
    std::size_t in_size = in.size() - in_pos, out_size = out.size() - out_pos;
    hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_size, in.data() + in_pos, &in_size, nullptr);
    if (LZ4F_isError(hint)) {
      const std::string what = LZ4F_getErrorName(hint);
      LZ4F_freeDecompressionContext(ctx);
      return BadInput(fmt::format("lz4: {}", what));
    }
    in_pos += in_size, out_pos += out_size;
    if (in_size == 0 && out_size == 0) break;  // no progress: output full or input exhausted
  }
  LZ4F_freeDecompressionContext(ctx);
  if (hint != 0) return BadInput(fmt::format("lz4: frame truncated after {} of {} bytes of output", out_pos, out.size()));
  if (out_pos != out.size()) return BadInput(fmt::format("lz4: {} bytes decompressed, {} stated", out_pos, out.size()));
  return out;
}

Result<std::vector<std::uint8_t>> unbz2(std::span<const std::uint8_t> in, std::vector<std::uint8_t> out) {
  if (in.size() > UINT_MAX || out.size() > UINT_MAX) return BadInput("bz2: chunk over 4 GiB");
  auto out_size = static_cast<unsigned>(out.size());
  const int rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &out_size,
                                            const_cast<char*>(reinterpret_cast<const char*>(in.data())),
                                            static_cast<unsigned>(in.size()), 0, 0);
  if (rc == BZ_OUTBUFF_FULL) return BadInput(fmt::format("bz2: more than the stated {} bytes", out.size()));
  if (rc != BZ_OK) return BadInput(fmt::format("bz2: damaged stream (error {})", rc));
  if (out_size != out.size()) return BadInput(fmt::format("bz2: {} bytes decompressed, {} stated", out_size, out.size()));
  return out;
}

}  // namespace

Result<std::vector<std::uint8_t>> decompress(std::span<const std::uint8_t> in, const std::string& compression,
                                             std::uint64_t uncompressed_size) {
  if (compression.empty() || compression == "none") {
    if (in.size() != uncompressed_size)
      return BadInput(fmt::format("uncompressed chunk of {} bytes, {} stated", in.size(), uncompressed_size));
    return std::vector<std::uint8_t>(in.begin(), in.end());
  }
  if (compression != "zstd" && compression != "lz4" && compression != "bz2")
    return BadInput(fmt::format("unknown compression '{}' (zstd, lz4, bz2 are read)", compression));
  if (uncompressed_size / kMaxRatio > in.size() + kSlack)
    return BadInput(fmt::format("{}: stated size {} is implausible for {} compressed bytes", compression, uncompressed_size, in.size()));
  std::vector<std::uint8_t> out(uncompressed_size);
  if (compression == "zstd") return unzstd(in, std::move(out));
  if (compression == "lz4") return unlz4(in, std::move(out));
  return unbz2(in, std::move(out));
}

Result<std::vector<std::uint8_t>> compress(std::span<const std::uint8_t> in, const std::string& compression) {
  std::vector<std::uint8_t> out;
  if (compression.empty() || compression == "none") return std::vector<std::uint8_t>(in.begin(), in.end());
  if (compression == "zstd") {
    out.resize(ZSTD_compressBound(in.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
    if (ZSTD_isError(n)) return BadInput(fmt::format("zstd: {}", ZSTD_getErrorName(n)));
    out.resize(n);
  } else if (compression == "lz4") {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;  // damage is then detected on read
    out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
    if (LZ4F_isError(n)) return BadInput(fmt::format("lz4: {}", LZ4F_getErrorName(n)));
    out.resize(n);
  } else if (compression == "bz2") {
    auto size = static_cast<unsigned>(in.size() + in.size() / 100 + 600);
    out.resize(size);
    const int rc = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(out.data()), &size,
                                            const_cast<char*>(reinterpret_cast<const char*>(in.data())),
                                            static_cast<unsigned>(in.size()), 9, 0, 0);
    if (rc != BZ_OK) return BadInput(fmt::format("bz2: compression failed (error {})", rc));
    out.resize(size);
  } else {
    return BadInput(fmt::format("unknown compression '{}'", compression));
  }
  return out;
}

}  // namespace texgrid::formats::rosbag
