#include "localize/laser/laser_model_kind.hpp"

#include <array>

namespace texgrid::localize {
namespace {

constexpr std::array<LaserModelKind, 3> kKinds = {LaserModelKind::likelihood, LaserModelKind::beam,
                                                  LaserModelKind::propagation};

}  // namespace

const char* laser_model_name(LaserModelKind kind) {
  switch (kind) {
    case LaserModelKind::likelihood: return "likelihood";
    case LaserModelKind::beam: return "beam";
    case LaserModelKind::propagation: return "propagation";
  }
  return "likelihood";
}

std::optional<LaserModelKind> parse_laser_model(std::string_view name) {
  for (const LaserModelKind kind : kKinds)
    if (name == laser_model_name(kind)) return kind;
  return std::nullopt;
}

std::string laser_model_names(std::string_view separator) {
  std::string names;
  for (const LaserModelKind kind : kKinds) {
    if (!names.empty()) names += separator;
    names += laser_model_name(kind);
  }
  return names;
}

}  // namespace texgrid::localize
