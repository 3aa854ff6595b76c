#include "pipeline/runner/stage_summary.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>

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

}  // namespace

nlohmann::json summarize_stage(const std::string& kind, const fs::path& folder) {
  nlohmann::json out = nlohmann::json::object();
  std::error_code ec;
  try {
    if (kind == "register" || kind == "ingest") return summarize_registration(folder / "scans.yaml");
    if (kind == "simulate") return summarize_registration(folder / "scans.yaml");
    if (kind == "build") return yaml_scalars(YAML::LoadFile((folder / "map.yaml").string()), "", 1);
    if (kind == "floor") return yaml_scalars(YAML::LoadFile((folder / "floor.yaml").string()), "", 0);
  } catch (const YAML::Exception&) {
    return out;
  }
  if (kind == "localize") return scalars(read_json(folder / "summary.json"));
  if (kind == "sweep") return read_json(folder / "disagreement.json");
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file()) continue;
    const auto name = entry.path().filename().string();
    if (kind == "eval" && entry.path().extension() == ".json") out[entry.path().stem().string()] = scalars(read_json(entry.path()));
    if (kind == "mesh") out[name] = entry.file_size(ec);
  }
  return out;
}

std::string summary_line(const std::string& kind, const nlohmann::json& s) {
  auto num = [&](const char* key) { return s.contains(key) && s[key].is_number() ? s[key].get<double>() : -1.0; };
  if (kind == "register" && s.contains("mean_rmse_m"))
    return fmt::format("{} scans, mean RMSE {:.4f} m, max {:.4f} m", s.value("scans", 0), num("mean_rmse_m"), num("max_rmse_m"));
  if (kind == "simulate" || kind == "ingest") return fmt::format("{} scans", s.value("scans", 0));
  if (kind == "build" && s.contains("voxels.occupied"))
    return fmt::format("{} at {} m: {:.0f} occupied, {:.0f} free voxels", s.value("backend", ""), num("resolution"),
                       num("voxels.occupied"), num("voxels.free"));
  if (kind == "floor" && s.contains("resolution")) return fmt::format("map_server {} map at {} m", s.value("mode", ""), num("resolution"));
  if (kind == "localize" && s.contains("updates")) {
    std::string line = fmt::format("{} {} updates, {} per update", s.value("sensor", ""), s.value("updates", 0),
                                   duration_text(num("mean_update_ms")));
    if (s.contains("quality.converged_weight"))  // the reference-free measures (null: not converged)
      line += s.contains("converged_update") ? fmt::format(", converged at update {}", s.value("converged_update", 0))
                                             : std::string(", not converged");
    if (s.contains("quality.mean_scan_fit")) line += fmt::format(", scan fit {:.0f}%", 100.0 * num("quality.mean_scan_fit"));
    if (s.contains("quality.mean_scan_fit_converged"))
      line += fmt::format(" ({:.0f}% from the converged update)", 100.0 * num("quality.mean_scan_fit_converged"));
    return line;
  }
  if (kind == "mesh") {
    std::string line;
    for (const auto& [k, v] : s.items()) line += fmt::format("{}{} ({:.1f} MB)", line.empty() ? "" : ", ", k, v.get<double>() / 1e6);
    return line;
  }
  if (kind == "sweep" && s.contains("sensors")) {
    std::string line;
    for (const auto& [sensor, rows] : s["sensors"].items())
      for (const auto& r : rows)
        line += fmt::format("{}{}@{}: mean {:.2f} max {:.2f} m", line.empty() ? "" : "; ", sensor, r.value("particles", 0),
                            r.value("mean_xy_m", 0.0), r.value("max_xy_m", 0.0));
    return line;
  }
  if (kind == "eval") {
    std::string line;
    for (const auto& [k, v] : s.items())
      if (v.contains("mean_xy_m"))
        line += fmt::format("{}{}: mean {:.3f} m max {:.3f} m", line.empty() ? "" : "; ", k, v.value("mean_xy_m", 0.0),
                            v.value("max_xy_m", 0.0));
    return line;
  }
  std::string line;
  int shown = 0;
  for (const auto& [k, v] : s.items()) {
    if (shown++ == 4) break;
    line += fmt::format("{}{}={}", line.empty() ? "" : ", ", k, v.is_number_float() ? fmt::format("{:.3g}", v.get<double>()) : v.dump());
  }
  return line;
}

}  // namespace texgrid::pipeline
