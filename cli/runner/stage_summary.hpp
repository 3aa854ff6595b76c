#pragma once
// Key figures of a finished stage, read back from its artefacts (so a skipped stage reports the
// same figures as the run that made it): registration RMSE, voxel counts, map size, errors.
// One reader and one line writer per kind of artefact; stage_kind.cpp says which stage uses which.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace texgrid::pipeline {

/// The stage kind's summarize (never fails: a figure that cannot be read is left out).
nlohmann::json summarize_stage(const std::string& kind, const std::filesystem::path& folder);

/// The stage kind's line for the closing table, e.g. "9 scans, mean RMSE 0.0040 m, max 0.0100 m".
std::string summary_line(const std::string& kind, const nlohmann::json& summary);

// Readers: the figures of one folder's artefacts.
nlohmann::json summarize_scans(const std::filesystem::path& folder);          ///< scans.yaml: count, registration RMSE
nlohmann::json summarize_map(const std::filesystem::path& folder);            ///< map.yaml: backend, resolution, voxels
nlohmann::json summarize_floor(const std::filesystem::path& folder);          ///< floor.yaml: mode, resolution
nlohmann::json summarize_localization(const std::filesystem::path& folder);   ///< summary.json
nlohmann::json summarize_sweep(const std::filesystem::path& folder);          ///< disagreement.json
nlohmann::json summarize_mesh(const std::filesystem::path& folder);           ///< file sizes
nlohmann::json summarize_eval(const std::filesystem::path& folder);           ///< every *.json's numbers
nlohmann::json summarize_nothing(const std::filesystem::path& folder);

// Line writers: fall back to generic_summary_line when the figures they need are missing.
std::string scans_summary_line(const nlohmann::json& s);
std::string registration_summary_line(const nlohmann::json& s);
std::string map_summary_line(const nlohmann::json& s);
std::string floor_summary_line(const nlohmann::json& s);
std::string localization_summary_line(const nlohmann::json& s);
std::string mesh_summary_line(const nlohmann::json& s);
std::string sweep_summary_line(const nlohmann::json& s);
std::string eval_summary_line(const nlohmann::json& s);
std::string generic_summary_line(const nlohmann::json& s);  ///< the first four figures, "key=value"

}  // namespace texgrid::pipeline
