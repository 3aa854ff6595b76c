#pragma once
// Log-odds in fixed point, and a run of clamped occupancy updates as one function, so that grid
// contributions built apart (shards of the scans) merge into exactly the belief one process gets.
//
// Every log-odds value texgrid adds or clamps to is a multiple of 2^-16 (OccupancyModel). Each
// update is x -> clamp(x + u, lo, hi); a run of them composes into one clamped shift
// f(x) = min(max(x + D, a), b), a form closed under composition:
//   g after f = clamp(x + D1 + D2, clamp(a1 + D2, a2, b2), clamp(b1 + D2, a2, b2)).
// Held as integers (units of 2^-16), D, a and b are exact however many updates they stand for;
// a shard keeps one shift per voxel for its scans, merging composes the shards in scan order and
// evaluates at the prior 0. Float sums in the single-process path are exact too (|x|, |u| < 2^7,
// so x + u needs at most 24 significant bits): both give the same float, bit for bit.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace texgrid::pipeline {

/// Log-odds values are multiples of 1 / kLogOddsScale.
inline constexpr double kLogOddsScale = 65536.0;

/// The nearest multiple of 2^-16, in those units.
inline std::int64_t log_odds_units(double log_odds) { return std::llround(log_odds * kLogOddsScale); }
inline float log_odds_of_units(std::int64_t units) { return static_cast<float>(static_cast<double>(units) / kLogOddsScale); }

struct ClampedShift {
  /// Far outside any reachable value, with room to add a lifetime of updates without overflow.
  static constexpr std::int64_t kUnbounded = std::int64_t{1} << 60;
  std::int64_t shift = 0;            ///< D
  std::int64_t lo = -kUnbounded;     ///< a
  std::int64_t hi = kUnbounded;      ///< b; lo <= hi

  /// The identity: no update yet.
  static ClampedShift identity() { return {}; }
  /// One update x -> clamp(x + update, lo, hi).
  static ClampedShift update(std::int64_t update, std::int64_t lo, std::int64_t hi) { return {update, lo, hi}; }

  std::int64_t operator()(std::int64_t x) const { return std::min(std::max(x + shift, lo), hi); }

  /// `later` applied after *this.
  ClampedShift then(const ClampedShift& later) const {
    const auto clamp = [&](std::int64_t v) { return std::min(std::max(v, later.lo), later.hi); };
    return {shift + later.shift, clamp(lo + later.shift), clamp(hi + later.shift)};
  }
  friend bool operator==(const ClampedShift&, const ClampedShift&) = default;
};

}  // namespace texgrid::pipeline
