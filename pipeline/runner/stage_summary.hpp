#pragma once
// Key figures of a finished stage, read back from its artefacts (so a skipped stage reports the
// same figures as the run that made it): registration RMSE, voxel counts, map size, errors.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace texgrid::pipeline {

/// Never fails: a figure that cannot be read is left out.
nlohmann::json summarize_stage(const std::string& kind, const std::filesystem::path& folder);

/// One line for the closing table, e.g. "rmse 0.004 m, 9 scans".
std::string summary_line(const std::string& kind, const nlohmann::json& summary);

}  // namespace texgrid::pipeline
