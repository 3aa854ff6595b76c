#include "formats/lzf.hpp"

#include <cstring>
#include <string>

namespace texgrid::formats {

std::string lzf_decompress(const unsigned char* in, std::size_t in_size, unsigned char* out, std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const std::size_t ctrl_at = ip;
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // literal run
      const std::size_t len = ctrl + 1;
      if (ip + len > in_size) return "literal run past the end of the data at byte " + std::to_string(ctrl_at);
      if (op + len > out_size) return "output overflow at byte " + std::to_string(ctrl_at);
      std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= in_size) return "back-reference cut off at byte " + std::to_string(ctrl_at);
      len += in[ip++];
    }
    if (ip >= in_size) return "back-reference cut off at byte " + std::to_string(ctrl_at);
    const std::size_t distance = ((ctrl & 0x1Fu) << 8) + in[ip++] + 1;
    len += 2;
    if (distance > op) return "back-reference before the start of the output at byte " + std::to_string(ctrl_at);
    if (op + len > out_size) return "output overflow at byte " + std::to_string(ctrl_at);
    const std::size_t ref = op - distance;
    for (std::size_t i = 0; i < len; ++i) out[op + i] = out[ref + i];  // may overlap: byte by byte
    op += len;
  }
  if (op != out_size)
    return "data expands to " + std::to_string(op) + " bytes, header says " + std::to_string(out_size);
  return {};
}

}  // namespace texgrid::formats
