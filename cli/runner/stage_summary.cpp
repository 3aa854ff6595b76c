#include "cli/runner/stage_summary.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>

#include "cli/runner/stage_kind.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

/// "35.3 ms", or "42.3 µs" below a millisecond (a laser update takes tens of µs).
std::string duration_text(double ms) {
  return 0.0 <= ms && ms < 1.0 ? fmt::format("{:.1f} µs", ms * 1e3) : fmt::format("{:.1f} ms", ms);
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json::object();
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nlohmann::json::object();
  }
}

/// Top-level numbers and strings of a JSON object (nested objects one level down, "a.b").
nlohmann::json scalars(const nlohmann::json& j) {
  nlohmann::json out = nlohmann::json::object();
  if (!j.is_object()) return out;
  for (const auto& [k, v] : j.items()) {
    if (v.is_number() || v.is_string() || v.is_boolean()) out[k] = v;
    if (v.is_object())
      for (const auto& [k2, v2] : v.items())
        if (v2.is_number() || v2.is_boolean()) out[k + "." + k2] = v2;
  }
  return out;
}

nlohmann::json yaml_scalars(const YAML::Node& node, const std::string& prefix, int depth) {
  nlohmann::json out = nlohmann::json::object();
  if (!node.IsMap()) return out;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) continue;  // a `? [a]: 1` key names no setting
    const std::string key = prefix + kv.first.Scalar();
    if (kv.second.IsScalar()) {
      try {
        out[key] = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        out[key] = kv.second.as<std::string>();
      }
    } else if (kv.second.IsMap() && depth > 0) {
      out.update(yaml_scalars(kv.second, key + ".", depth - 1));
    }
  }
  return out;
}

nlohmann::json summarize_registration(const fs::path& scans_yaml) {
  nlohmann::json out = nlohmann::json::object();
  try {
    const YAML::Node root = YAML::LoadFile(scans_yaml.string());
    out["scans"] = root["scans"].size();
    const YAML::Node reg = root["registration"];
    if (!reg) return out;
    double sum = 0.0, worst = 0.0;
    int n = 0, converged = 0;
    for (const auto& s : reg["scans"]) {
      const double rmse = s["rmse_m"] ? s["rmse_m"].as<double>() : s["rmse"].as<double>(0.0);
      sum += rmse;
      worst = std::max(worst, rmse);
      converged += s["converged"].as<bool>(false) ? 1 : 0;
      ++n;
    }
    if (n > 0) {
      out["mean_rmse_m"] = sum / n;
      out["max_rmse_m"] = worst;
      out["converged"] = converged;
    }
  } catch (const YAML::Exception&) {
  }
  return out;
}

/// A YAML file's settings, or nothing when it cannot be read.
nlohmann::json yaml_file_scalars(const fs::path& path, int depth) {
  try {
    return yaml_scalars(YAML::LoadFile(path.string()), "", depth);
  } catch (const YAML::Exception&) {
    return nlohmann::json::object();
  }
}

std::string scans_line(const nlohmann::json& s) { return fmt::format("{} scans", s.value("scans", 0)); }

double number(const nlohmann::json& s, const char* key) {
  return s.contains(key) && s[key].is_number() ? s[key].get<double>() : -1.0;
}

}  // namespace

nlohmann::json summarize_scans(const fs::path& folder) { return summarize_registration(folder / "scans.yaml"); }

nlohmann::json summarize_map(const fs::path& folder) { return yaml_file_scalars(folder / "map.yaml", 1); }

nlohmann::json summarize_floor(const fs::path& folder) { return yaml_file_scalars(folder / "floor.yaml", 0); }

nlohmann::json summarize_localization(const fs::path& folder) {
  std::error_code ec;
  if (fs::exists(folder / "summary.json", ec)) return scalars(read_json(folder / "summary.json"));
  nlohmann::json out = nlohmann::json::object();  // a building: one run per storey, storey_K/summary.json
  for (int k = 0;; ++k) {
    const std::string storey = fmt::format("storey_{}", k);
    if (!fs::exists(folder / storey / "summary.json", ec)) break;
    out[storey] = scalars(read_json(folder / storey / "summary.json"));
  }
  return out;
}

nlohmann::json summarize_sweep(const fs::path& folder) { return read_json(folder / "disagreement.json"); }

nlohmann::json summarize_mesh(const fs::path& folder) {
  nlohmann::json out = nlohmann::json::object();
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.is_regular_file()) out[entry.path().filename().string()] = entry.file_size(ec);
  return out;
}

nlohmann::json summarize_eval(const fs::path& folder) {
  nlohmann::json out = nlohmann::json::object();
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      out[entry.path().stem().string()] = scalars(read_json(entry.path()));
  return out;
}

nlohmann::json summarize_nothing(const fs::path&) { return nlohmann::json::object(); }

std::string scans_summary_line(const nlohmann::json& s) { return scans_line(s); }

std::string registration_summary_line(const nlohmann::json& s) {
  if (!s.contains("mean_rmse_m")) return generic_summary_line(s);
  return fmt::format("{} scans, mean RMSE {:.4f} m, max {:.4f} m", s.value("scans", 0), number(s, "mean_rmse_m"),
                     number(s, "max_rmse_m"));
}

std::string map_summary_line(const nlohmann::json& s) {
  if (!s.contains("voxels.occupied")) return generic_summary_line(s);
  return fmt::format("{} at {} m: {:.0f} occupied, {:.0f} free voxels", s.value("backend", ""), number(s, "resolution"),
                     number(s, "voxels.occupied"), number(s, "voxels.free"));
}

std::string floor_summary_line(const nlohmann::json& s) {
  if (!s.contains("resolution")) return generic_summary_line(s);
  return fmt::format("map_server {} map at {} m", s.value("mode", ""), number(s, "resolution"));
}

std::string localization_summary_line(const nlohmann::json& s) {
  if (!s.contains("updates") && s.contains("storey_0")) {  // one run per storey
    std::string line;
    for (int k = 0; s.contains(fmt::format("storey_{}", k)); ++k)
      line += fmt::format("{}storey {}: {}", k == 0 ? "" : "; ", k, localization_summary_line(s[fmt::format("storey_{}", k)]));
    return line;
  }
  if (!s.contains("updates")) return generic_summary_line(s);
  std::string line = fmt::format("{} {} updates, {} per update", s.value("sensor", ""), s.value("updates", 0),
                                 duration_text(number(s, "mean_update_ms")));
  if (s.contains("quality.converged_weight"))  // the reference-free measures (null: not converged)
    line += s.contains("converged_update") ? fmt::format(", converged at update {}", s.value("converged_update", 0))
                                           : std::string(", not converged");
  if (s.contains("quality.mean_scan_fit")) line += fmt::format(", scan fit {:.0f}%", 100.0 * number(s, "quality.mean_scan_fit"));
  if (s.contains("quality.mean_scan_fit_converged"))
    line += fmt::format(" ({:.0f}% from the converged update)", 100.0 * number(s, "quality.mean_scan_fit_converged"));
  return line;
}

std::string mesh_summary_line(const nlohmann::json& s) {
  std::string line;
  for (const auto& [k, v] : s.items()) line += fmt::format("{}{} ({:.1f} MB)", line.empty() ? "" : ", ", k, v.get<double>() / 1e6);
  return line;
}

std::string sweep_summary_line(const nlohmann::json& s) {
  if (!s.contains("sensors")) return generic_summary_line(s);
  std::string line;
  for (const auto& [sensor, rows] : s["sensors"].items())
    for (const auto& r : rows)
      line += fmt::format("{}{}@{}: mean {:.2f} max {:.2f} m", line.empty() ? "" : "; ", sensor, r.value("particles", 0),
                          r.value("mean_xy_m", 0.0), r.value("max_xy_m", 0.0));
  return line;
}

std::string eval_summary_line(const nlohmann::json& s) {
  std::string line;
  for (const auto& [k, v] : s.items())
    if (v.contains("mean_xy_m"))
      line += fmt::format("{}{}: mean {:.3f} m max {:.3f} m", line.empty() ? "" : "; ", k, v.value("mean_xy_m", 0.0),
                          v.value("max_xy_m", 0.0));
  return line;
}

std::string generic_summary_line(const nlohmann::json& s) {
  std::string line;
  int shown = 0;
  for (const auto& [k, v] : s.items()) {
    if (shown++ == 4) break;
    line += fmt::format("{}{}={}", line.empty() ? "" : ", ", k, v.is_number_float() ? fmt::format("{:.3g}", v.get<double>()) : v.dump());
  }
  return line;
}

nlohmann::json summarize_stage(const std::string& kind, const fs::path& folder) {
  return stage_kind(kind).summarize(folder);
}

std::string summary_line(const std::string& kind, const nlohmann::json& summary) {
  return stage_kind(kind).summary_line(summary);
}

}  // namespace texgrid::pipeline
