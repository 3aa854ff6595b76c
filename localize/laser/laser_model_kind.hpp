#pragma once
// Which laser sensor model weighs the particles, by name (laser_models.hpp: the likelihood field and
// the beam model of Thrun, Burgard, Fox ch. 6; Eliazar & Parr's ray propagation).
#include <optional>
#include <string>
#include <string_view>

namespace texgrid::localize {

enum class LaserModelKind { likelihood, beam, propagation };

/// "likelihood", "beam" or "propagation".
const char* laser_model_name(LaserModelKind kind);

/// The kind a name stands for; nullopt for any other name.
std::optional<LaserModelKind> parse_laser_model(std::string_view name);

/// Every kind's name in enum order, joined by `separator` (help texts and error messages).
std::string laser_model_names(std::string_view separator = ", ");

}  // namespace texgrid::localize
