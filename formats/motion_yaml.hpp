#pragma once
// motion.yaml: a motion model's noise parameters by name, beside a robot log or a map, e.g.
//   model: eliazar-parr   # optional: the model they are for (eliazar-parr | odometry)
//   sigma_dd: 0.12        # any parameters of it; the others keep their defaults
//   sigma_tt: 0.05
// The reader knows no model: the caller passes the names it accepts.
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "formats/status.hpp"

namespace texgrid::formats {

inline constexpr const char* kMotionYaml = "motion.yaml";

struct MotionYaml {
  std::string model;                                       ///< empty: not given
  std::vector<std::pair<std::string, double>> parameters;  ///< in file order
};

/// kBadInput naming the file and line for a syntax error, a key not in `known` (nor "model"), a
/// value that is not a finite number, or `model` not one of `models`.
Result<MotionYaml> read_motion_yaml(const std::filesystem::path& path, std::span<const std::string> known,
                                    std::span<const std::string> models);

/// Writes `yaml` (model first, then the parameters in order, full precision) atomically; `header`
/// lines become comments at the top.
Status write_motion_yaml(const std::filesystem::path& path, const MotionYaml& yaml,
                         std::span<const std::string> header = {});

}  // namespace texgrid::formats
