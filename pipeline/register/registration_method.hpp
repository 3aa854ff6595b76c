#pragma once
// The pairwise registration methods by name: what `texgrid register --method` and the pipeline
// file's `register: {method}` take. Header-only, so the runner reads a method without linking PCL.
#include <optional>
#include <string_view>

namespace texgrid::pipeline {

enum class RegistrationMethod { kGicp, kNdt, kIcp };

/// "gicp" | "ndt" | "icp"; nullopt for anything else.
inline std::optional<RegistrationMethod> parse_registration_method(std::string_view name) {
  if (name == "gicp") return RegistrationMethod::kGicp;
  if (name == "ndt") return RegistrationMethod::kNdt;
  if (name == "icp") return RegistrationMethod::kIcp;
  return std::nullopt;
}

inline std::string_view registration_method_name(RegistrationMethod method) {
  switch (method) {
    case RegistrationMethod::kGicp: return "gicp";
    case RegistrationMethod::kNdt: return "ndt";
    case RegistrationMethod::kIcp: return "icp";
  }
  return "gicp";
}

}  // namespace texgrid::pipeline
