#include "formats/motion_yaml.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "formats/atomic_file.hpp"
#include "formats/yaml_fields.hpp"

namespace texgrid::formats {
namespace {

std::string joined(std::span<const std::string> names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool contains(std::span<const std::string> names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

Result<MotionYaml> read_motion_yaml(const std::filesystem::path& path, std::span<const std::string> known,
                                    std::span<const std::string> models) {
  auto root = yaml::load_file(path);
  if (!root) return root.error();
  const std::string where = path.string();
  MotionYaml out;
  if (root->IsNull()) return out;  // an empty file sets nothing
  if (!root->IsMap()) return BadInput(fmt::format("{}: expected a mapping of motion-model parameters", where));
  for (const auto& kv : *root) {
    const auto key = yaml::key_text(kv.first, where);
    if (!key) return key.error();
    if (*key == "model") {
      if (auto st = yaml::read_field(*root, "model", out.model, where); !st) return st.error();
      if (!contains(models, out.model))
        return BadInput(fmt::format("{} ({}): model '{}' is not one of {}", where, yaml::line_of(kv.second), out.model,
                                    joined(models)));
      continue;
    }
    if (!contains(known, *key))
      return BadInput(fmt::format("{} ({}): unknown parameter '{}' (expected model or one of {})", where,
                                  yaml::line_of(kv.first), *key, joined(known)));
    double value = 0.0;
    if (auto st = yaml::read_field(*root, key->c_str(), value, where); !st) return st.error();
    out.parameters.emplace_back(*key, value);
  }
  return out;
}

Status write_motion_yaml(const std::filesystem::path& path, const MotionYaml& yaml,
                         std::span<const std::string> header) {
  return write_file_atomic(path, [&](std::ostream& out) -> Status {
    for (const auto& line : header) out << "# " << line << "\n";
    if (!yaml.model.empty()) out << "model: " << yaml.model << "\n";
    for (const auto& [name, value] : yaml.parameters) out << fmt::format("{}: {}\n", name, value);
    return {};
  });
}

}  // namespace texgrid::formats
