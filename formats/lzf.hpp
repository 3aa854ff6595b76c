#pragma once
// LZF decompression (the codec of PCD's binary_compressed), written from the liblzf format:
// a control byte < 32 starts a literal run of ctrl + 1 bytes; otherwise the top 3 bits hold a
// back-reference length (7 = read one more length byte), the low 5 bits and the next byte its
// distance - 1.
#include <cstddef>
#include <string>

namespace texgrid::formats {

/// Decompresses `in` into exactly `out_size` bytes at `out`. Returns an empty string on success,
/// else what is wrong with the data (with the byte offset into the compressed block).
std::string lzf_decompress(const unsigned char* in, std::size_t in_size, unsigned char* out, std::size_t out_size);

/// The most bytes `in_size` compressed bytes can expand to (a 2-byte back-reference yields 264).
constexpr std::size_t lzf_max_expansion(std::size_t in_size) { return in_size * 132 + 8; }

}  // namespace texgrid::formats
