#pragma once
// Internal helpers for the YAML artefacts (scans.yaml, camera.yaml, map_server yaml): loading with
// parse errors that carry line and column, and typed field access whose errors name the file, the
// place and the field. Only included from .cpp files (yaml-cpp is a private dependency).
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>

#include "formats/status.hpp"

namespace texgrid::formats::yaml {

/// "line L" of a node (1-based), or "" when yaml-cpp has no mark for it.
inline std::string line_of(const YAML::Node& node) {
  const auto mark = node.Mark();
  return mark.line >= 0 ? fmt::format("line {}", mark.line + 1) : std::string("?");
}

/// A mapping key as text; a key that is itself a sequence or a mapping (`? [a]: 1`) is a
/// kBadInput naming `where` and its line.
inline Result<std::string> key_text(const YAML::Node& key, const std::string& where) {
  if (!key.IsScalar()) return BadInput(fmt::format("{} ({}): expected a plain key, got a sequence or mapping", where, line_of(key)));
  return key.Scalar();
}

/// Loads a YAML file; a missing file or a syntax error is a kBadInput naming the file (and line/column).
inline Result<YAML::Node> load_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return BadInput(fmt::format("{}: no such file", path.string()));
  try {
    return YAML::LoadFile(path.string());
  } catch (const YAML::ParserException& e) {
    return BadInput(fmt::format("{}: line {}, column {}: YAML syntax error: {}", path.string(), e.mark.line + 1,
                                e.mark.column + 1, e.msg));
  } catch (const YAML::Exception& e) {
    return BadInput(fmt::format("{}: cannot read: {}", path.string(), e.what()));
  }
}

/// Reads `map[key]` as T into `out`. `where` names the file and the entry ("scans.yaml: scan 'a'").
/// Missing fields are errors unless `optional` (then `out` keeps its value). Doubles must be finite.
template <class T>
Status read_field(const YAML::Node& map, const char* key, T& out, const std::string& where, bool optional = false) {
  if (!map.IsMap()) return BadInput(fmt::format("{} ({}): expected a mapping with field '{}'", where, line_of(map), key));
  const YAML::Node node = map[key];
  if (!node.IsDefined() || node.IsNull()) {
    if (optional) return {};
    return BadInput(fmt::format("{} ({}): missing field '{}'", where, line_of(map), key));
  }
  try {
    out = node.as<T>();
  } catch (const YAML::Exception&) {
    const std::string text = node.IsScalar() ? node.Scalar() : std::string("a non-scalar");
    return BadInput(fmt::format("{} ({}): field '{}': cannot read '{}' as {}", where, line_of(node), key, text,
                                std::is_same_v<T, bool>           ? "true/false"
                                : std::is_floating_point_v<T>     ? "a number"
                                : std::is_integral_v<T>           ? "an integer"
                                                                  : "text"));
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(out)) return BadInput(fmt::format("{} ({}): field '{}' is not finite", where, line_of(node), key));
  }
  return {};
}

/// Reads a sequence of exactly `n` finite numbers (e.g. translation [x, y, z]).
template <std::size_t N>
Status read_numbers(const YAML::Node& map, const char* key, double (&out)[N], const std::string& where) {
  const YAML::Node node = map[key];
  if (!node.IsDefined() || node.IsNull()) return BadInput(fmt::format("{} ({}): missing field '{}'", where, line_of(map), key));
  if (!node.IsSequence() || node.size() != N)
    return BadInput(fmt::format("{} ({}): field '{}' must be a list of {} numbers", where, line_of(node), key, N));
  for (std::size_t i = 0; i < N; ++i) {
    try {
      out[i] = node[i].as<double>();
    } catch (const YAML::Exception&) {
      return BadInput(fmt::format("{} ({}): field '{}'[{}]: '{}' is not a number", where, line_of(node), key, i,
                                  node[i].IsScalar() ? node[i].Scalar() : std::string("?")));
    }
    if (!std::isfinite(out[i])) return BadInput(fmt::format("{} ({}): field '{}'[{}] is not finite", where, line_of(node), key, i));
  }
  return {};
}

}  // namespace texgrid::formats::yaml
