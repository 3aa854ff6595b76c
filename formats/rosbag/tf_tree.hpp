#pragma once
// The transform tree of a bag (/tf and /tf_static, as tf2 keeps it): each frame has one parent;
// static edges hold one transform, dynamic edges a time series interpolated at the query time
// (translation linear, rotation slerp). No I/O: the bag reader feeds it.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "formats/pose.hpp"
#include "formats/status.hpp"

namespace texgrid::formats::rosbag {

struct TfTreeConfig {
  double max_extrapolation_s = 0.2;  ///< [s] a dynamic edge answers this far outside its stamps (held at the end)
};

class TfTree {
 public:
  explicit TfTree(TfTreeConfig config = {}) : config_(config) {}
  /// T_parent_child at `stamp_ns`. A frame that changes parent keeps the last one (tf2 does too).
  void add(const std::string& parent, const std::string& child, std::int64_t stamp_ns, const Pose3& T_parent_child,
           bool is_static);
  /// T_target_source at `stamp_ns` (maps source coordinates into target), or kBadInput saying which
  /// frames are unknown or unconnected, or which edge has no transform near that time.
  Result<Pose3> lookup(const std::string& target, const std::string& source, std::int64_t stamp_ns) const;
  bool has_frame(const std::string& frame) const;
  /// Every frame, sorted; with its parent ("" for roots) and whether the edge to the parent is static.
  struct FrameInfo {
    std::string frame, parent;
    bool is_static = false;
    std::size_t transforms = 0;
  };
  std::vector<FrameInfo> frames() const;
  /// Stamps of the dynamic edges on the path from `source` up to `target` (sorted, unique): where
  /// odometry read from /tf has its readings.
  std::vector<std::int64_t> dynamic_stamps(const std::string& target, const std::string& source) const;

 private:
  struct Stamped {
    std::int64_t stamp_ns;
    Pose3 T;
  };
  struct Edge {
    std::string parent;
    bool is_static = false;
    std::vector<Stamped> series;  ///< time-sorted
  };
  Result<Pose3> edge_at(const std::string& child, const Edge& edge, std::int64_t stamp_ns) const;
  /// child .. root
  std::vector<std::string> chain(const std::string& frame) const;
  TfTreeConfig config_;
  std::map<std::string, Edge> edges_;  ///< by child frame
};

}  // namespace texgrid::formats::rosbag
