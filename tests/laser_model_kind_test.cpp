// The laser model names: every kind prints a name that parses back to it; other names do not parse,
// and `texgrid localize --model` and the pipeline file's `model:` refuse them.
#include <gtest/gtest.h>

#include "localize/laser/laser_model_kind.hpp"
#include "localize/sensors/sensor_factory.hpp"

using namespace texgrid::localize;

TEST(LaserModelKind, NamesParseBackAndOthersDoNot) {
  for (const auto kind : {LaserModelKind::likelihood, LaserModelKind::beam, LaserModelKind::propagation})
    EXPECT_EQ(parse_laser_model(laser_model_name(kind)), kind) << laser_model_name(kind);
  EXPECT_EQ(laser_model_names(), "likelihood, beam, propagation");
  EXPECT_FALSE(parse_laser_model("nope").has_value());
  EXPECT_FALSE(parse_laser_model("Beam").has_value());
  EXPECT_FALSE(parse_laser_model("").has_value());
  EXPECT_EQ(SensorConfig{}.laser_model, LaserModelKind::likelihood) << "the likelihood field is the default";
}
