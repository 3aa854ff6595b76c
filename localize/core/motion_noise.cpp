#include "localize/core/motion_noise.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace texgrid::localize {
namespace {

/// Pointer to the named field, or nullptr.
template <class Config>
auto* field(Config& c, std::string_view name) {
  using D = std::conditional_t<std::is_const_v<Config>, const double, double>;
  auto& ep = c.eliazar_parr;
  auto& od = c.odometry;
  const std::pair<const char*, D*> fields[] = {
      {"mu_dd", &ep.mu_dd},       {"mu_dt", &ep.mu_dt},       {"mu_cd", &ep.mu_cd},       {"mu_ct", &ep.mu_ct},
      {"mu_td", &ep.mu_td},       {"mu_tt", &ep.mu_tt},       {"sigma_dd", &ep.sigma_dd}, {"sigma_dt", &ep.sigma_dt},
      {"sigma_cd", &ep.sigma_cd}, {"sigma_ct", &ep.sigma_ct}, {"sigma_td", &ep.sigma_td}, {"sigma_tt", &ep.sigma_tt},
      {"alpha1", &od.alpha1},     {"alpha2", &od.alpha2},     {"alpha3", &od.alpha3},     {"alpha4", &od.alpha4}};
  for (const auto& [n, p] : fields)
    if (name == n) return p;
  return static_cast<D*>(nullptr);
}

}  // namespace

const std::vector<std::string>& motion_model_names() {
  static const std::vector<std::string> names = {"eliazar-parr", "odometry"};
  return names;
}

std::vector<std::string> motion_parameter_names(std::string_view model) {
  if (model == "eliazar-parr")
    return {"mu_dd", "mu_dt", "mu_cd", "mu_ct", "mu_td", "mu_tt",
            "sigma_dd", "sigma_dt", "sigma_cd", "sigma_ct", "sigma_td", "sigma_tt"};
  if (model == "odometry") return {"alpha1", "alpha2", "alpha3", "alpha4"};
  return {};
}

const std::vector<std::string>& motion_parameter_names() {
  static const std::vector<std::string> names = [] {
    auto all = motion_parameter_names("eliazar-parr");
    const auto odometry = motion_parameter_names("odometry");
    all.insert(all.end(), odometry.begin(), odometry.end());
    return all;
  }();
  return names;
}

Status set_motion_parameter(MotionNoiseConfig& config, std::string_view name, double value) {
  double* p = field(config, name);
  if (p == nullptr) return Error{ErrorCode::kUsage, fmt::format("unknown motion-model parameter '{}'", name)};
  if (!std::isfinite(value)) return BadInput(fmt::format("motion-model parameter {}: {} is not finite", name, value));
  const bool spread = name.starts_with("sigma_") || name.starts_with("alpha");
  if (spread && value < 0.0) return BadInput(fmt::format("motion-model parameter {}: a spread cannot be negative ({})", name, value));
  *p = value;
  return {};
}

double motion_parameter(const MotionNoiseConfig& config, std::string_view name) {
  const double* p = field(config, name);
  return p == nullptr ? 0.0 : *p;
}

Status apply_motion_parameters(MotionNoiseConfig& config, std::string_view text) {
  while (!text.empty()) {
    const auto comma = text.find(',');
    const std::string_view item = text.substr(0, comma);
    text = comma == std::string_view::npos ? std::string_view() : text.substr(comma + 1);
    const auto eq = item.find('=');
    double value = 0.0;
    const char* begin = eq == std::string_view::npos ? nullptr : item.data() + eq + 1;
    const auto parsed = begin ? std::from_chars(begin, item.data() + item.size(), value) : std::from_chars_result{};
    if (begin == nullptr || parsed.ec != std::errc() || parsed.ptr != item.data() + item.size())
      return Error{ErrorCode::kUsage, fmt::format("--motion-noise: expected NAME=VALUE[,NAME=VALUE...], got '{}'", item)};
    if (auto st = set_motion_parameter(config, item.substr(0, eq), value); !st)
      return Error{ErrorCode::kUsage, "--motion-noise: " + st.error().message};
  }
  return {};
}

std::unique_ptr<MotionModel> make_motion_model(std::string_view name, const MotionNoiseConfig& config) {
  if (name == "eliazar-parr") return std::make_unique<EliazarParrMotionModel>(config.eliazar_parr);
  if (name == "odometry") return std::make_unique<OdometryMotionModel>(config.odometry);
  return nullptr;
}

}  // namespace texgrid::localize
