#pragma once
// Distinct packed voxel keys numbered in order of first insertion: an open-addressing hash table
// (linear probing, Fibonacci hashing) whose storage is kept across clear() calls, so one scan
// after another reuses the same pages. Internal to scan_update.cpp.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

namespace texgrid::pipeline {

class KeyTable {
 public:
  /// Empties the table for at most `max_keys` distinct keys (a load factor of at most 1/2).
  void clear(std::size_t max_keys) {
    const std::size_t capacity = std::bit_ceil(std::max<std::size_t>(16, 2 * max_keys));
    shift_ = 64 - std::countr_zero(capacity);
    keys_.assign(capacity, kEmpty);
    rows_.resize(capacity);
    size_ = 0;
  }
  /// The row of `packed` (a key that is never ~0), numbering it size() first when it is new.
  std::uint32_t insert(std::uint64_t packed, bool* inserted = nullptr) {
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t slot = (packed * 0x9e3779b97f4a7c15ull) >> shift_;; slot = (slot + 1) & mask) {
      if (keys_[slot] == packed) {
        if (inserted != nullptr) *inserted = false;
        return rows_[slot];
      }
      if (keys_[slot] == kEmpty) {
        keys_[slot] = packed;
        rows_[slot] = size_;
        if (inserted != nullptr) *inserted = true;
        return size_++;
      }
    }
  }
  std::uint32_t size() const { return size_; }

 private:
  static constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> rows_;
  int shift_ = 60;
  std::uint32_t size_ = 0;
};

}  // namespace texgrid::pipeline
