// zstd (libzstd streaming), lz4 frames (liblz4's LZ4F API) and bz2 (libbz2 streaming), into a buffer
// that grows with the output up to the size the container states.
#include "formats/rosbag/decompress.hpp"

#include <bzlib.h>
#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <climits>
#include <memory>

namespace texgrid::formats::rosbag {
namespace {

/// Output that grows as the decoder produces it, up to one byte past the size the container states
/// (so that "more than stated" shows as a full buffer): a damaged length cannot make the reader
/// allocate more than the data really holds.
class GrowingOutput {
 public:
  GrowingOutput(std::uint64_t stated, std::size_t compressed) : stated_(stated) {
    buffer_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(stated + 1, std::max<std::uint64_t>(1u << 16, 4u * compressed))));
  }
  /// More room; false when the buffer already holds more than the stated size.
  bool grow() {
    if (buffer_.size() > stated_) return false;
    buffer_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(stated_ + 1, 2 * std::uint64_t(buffer_.size()))));
    return true;
  }
  std::uint8_t* at(std::size_t pos) { return buffer_.data() + pos; }
  std::size_t capacity() const { return buffer_.size(); }
  Result<std::vector<std::uint8_t>> finish(std::size_t produced, const char* codec) {
    if (produced != stated_) return BadInput(fmt::format("{}: {} bytes decompressed, {} stated", codec, produced, stated_));
    buffer_.resize(produced);
    return std::move(buffer_);
  }

 private:
  std::uint64_t stated_;
  std::vector<std::uint8_t> buffer_;
};

Result<std::vector<std::uint8_t>> unzstd(std::span<const std::uint8_t> in, GrowingOutput out) {
  std::unique_ptr<ZSTD_DStream, std::size_t (*)(ZSTD_DStream*)> ctx(ZSTD_createDStream(), ZSTD_freeDStream);
  if (!ctx) return BadInput("zstd: cannot create a context");
  ZSTD_inBuffer src{in.data(), in.size(), 0};
  std::size_t produced = 0;
  while (true) {
    ZSTD_outBuffer dst{out.at(0), out.capacity(), produced};
    const std::size_t rc = ZSTD_decompressStream(ctx.get(), &dst, &src);
    produced = dst.pos;
    if (ZSTD_isError(rc)) return BadInput(fmt::format("zstd: {}", ZSTD_getErrorName(rc)));
    if (rc == 0 && src.pos == src.size) break;  // every frame complete
    if (dst.pos == dst.size) {
      if (!out.grow()) return BadInput("zstd: more data than the stated size");
    } else if (src.pos == src.size) {
      return BadInput(fmt::format("zstd: stream truncated after {} bytes of output", produced));
    }
  }
  return out.finish(produced, "zstd");
}

Result<std::vector<std::uint8_t>> unlz4(std::span<const std::uint8_t> in, GrowingOutput out) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) return BadInput("lz4: cannot create a context");
  std::unique_ptr<LZ4F_dctx, LZ4F_errorCode_t (*)(LZ4F_dctx*)> ctx(raw, LZ4F_freeDecompressionContext);
  std::size_t in_pos = 0, produced = 0, hint = 1;
  while (hint != 0) {
    if (produced == out.capacity() && !out.grow()) return BadInput("lz4: more data than the stated size");
    std::size_t in_size = in.size() - in_pos, out_size = out.capacity() - produced;
    hint = LZ4F_decompress(ctx.get(), out.at(produced), &out_size, in.data() + in_pos, &in_size, nullptr);
    if (LZ4F_isError(hint)) return BadInput(fmt::format("lz4: {}", LZ4F_getErrorName(hint)));
    in_pos += in_size, produced += out_size;
    if (hint != 0 && in_pos == in.size() && produced < out.capacity())
      return BadInput(fmt::format("lz4: frame truncated after {} bytes of output", produced));
  }
  return out.finish(produced, "lz4");
}

Result<std::vector<std::uint8_t>> unbz2(std::span<const std::uint8_t> in, GrowingOutput out) {
  if (in.size() > UINT_MAX) return BadInput("bz2: chunk over 4 GiB");
  bz_stream stream{};
  if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) return BadInput("bz2: cannot create a context");
  stream.next_in = const_cast<char*>(reinterpret_cast<const char*>(in.data()));
  stream.avail_in = static_cast<unsigned>(in.size());
  std::size_t produced = 0;
  int rc = BZ_OK;
  std::string error;
  while (rc == BZ_OK) {
    if (produced == out.capacity() && !out.grow()) {
      error = "bz2: more data than the stated size";
      break;
    }
    const std::size_t room = std::min<std::size_t>(out.capacity() - produced, UINT_MAX);
    stream.next_out = reinterpret_cast<char*>(out.at(produced));
    stream.avail_out = static_cast<unsigned>(room);
    rc = BZ2_bzDecompress(&stream);
    produced += room - stream.avail_out;
    if (rc == BZ_OK && stream.avail_in == 0 && stream.avail_out > 0) {
      error = fmt::format("bz2: stream truncated after {} bytes of output", produced);
      break;
    }
  }
  BZ2_bzDecompressEnd(&stream);
  if (!error.empty()) return BadInput(error);
  if (rc != BZ_STREAM_END) return BadInput(fmt::format("bz2: damaged stream (error {})", rc));
  return out.finish(produced, "bz2");
}

}  // namespace

Result<std::vector<std::uint8_t>> decompress(std::span<const std::uint8_t> in, const std::string& compression,
                                             std::uint64_t uncompressed_size) {
  if (compression.empty() || compression == "none") {
    if (in.size() != uncompressed_size)
      return BadInput(fmt::format("uncompressed chunk of {} bytes, {} stated", in.size(), uncompressed_size));
    return std::vector<std::uint8_t>(in.begin(), in.end());
  }
  GrowingOutput out(uncompressed_size, in.size());
  if (compression == "zstd") return unzstd(in, std::move(out));
  if (compression == "lz4") return unlz4(in, std::move(out));
  if (compression == "bz2") return unbz2(in, std::move(out));
  return BadInput(fmt::format("unknown compression '{}' (zstd, lz4, bz2 are read)", compression));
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
