#pragma once
// The motion models' noise parameters as data: both models' configurations in one struct, each
// parameter reachable by its name (the names of motion.yaml and --motion-noise), and the model
// built from them.
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formats/status.hpp"
#include "localize/core/motion_model.hpp"

namespace texgrid::localize {

struct MotionNoiseConfig {
  EliazarParrConfig eliazar_parr;  ///< mu_dd ... sigma_tt
  OdometryModelConfig odometry;    ///< alpha1 ... alpha4
};

/// The motion models by name: "eliazar-parr", "odometry".
const std::vector<std::string>& motion_model_names();
/// Every parameter name of both models (they do not overlap).
const std::vector<std::string>& motion_parameter_names();
/// The parameter names of one model (empty for an unknown model).
std::vector<std::string> motion_parameter_names(std::string_view model);

/// Sets the named parameter. kUsage for an unknown name; kBadInput for a negative spread
/// (sigma_*, alpha*) or a value that is not finite.
Status set_motion_parameter(MotionNoiseConfig& config, std::string_view name, double value);
/// The value of a named parameter (0 for an unknown name).
double motion_parameter(const MotionNoiseConfig& config, std::string_view name);

/// "name=value,name=value" (the --motion-noise text) applied in order; errors name the item.
Status apply_motion_parameters(MotionNoiseConfig& config, std::string_view text);

/// The model `name` with its parameters from `config`; nullptr for an unknown name.
std::unique_ptr<MotionModel> make_motion_model(std::string_view name, const MotionNoiseConfig& config);

}  // namespace texgrid::localize
