// Motion-model noise parameters as data: names, --motion-noise text, motion.yaml, and the models
// built from them sampling with the configured spreads.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "formats/motion_yaml.hpp"
#include "localize/core/motion_noise.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid::localize {
namespace {

namespace fs = std::filesystem;

TEST(MotionParameters, EveryParameterByName) {
  MotionNoiseConfig c;
  EXPECT_EQ(motion_parameter_names().size(), 16u);
  EXPECT_EQ(motion_parameter_names("odometry").size(), 4u);
  EXPECT_TRUE(motion_parameter_names("ackermann").empty());
  int i = 0;
  for (const auto& name : motion_parameter_names()) {
    const double v = 0.01 * ++i;
    ASSERT_TRUE(set_motion_parameter(c, name, v).ok()) << name;
    EXPECT_EQ(motion_parameter(c, name), v) << name;
  }
  EXPECT_EQ(c.eliazar_parr.sigma_tt, 0.01 * 12);
  EXPECT_EQ(c.odometry.alpha4, 0.01 * 16);
  EXPECT_EQ(set_motion_parameter(c, "sigma_xx", 1.0).error().code, ErrorCode::kUsage);
  EXPECT_EQ(set_motion_parameter(c, "sigma_dd", -0.1).error().code, ErrorCode::kBadInput);
  EXPECT_EQ(set_motion_parameter(c, "alpha1", NAN).error().code, ErrorCode::kBadInput);
  EXPECT_TRUE(set_motion_parameter(c, "mu_dd", -0.05).ok());  // a bias may be negative
}

TEST(MotionParameters, CommandLineText) {
  MotionNoiseConfig c;
  ASSERT_TRUE(apply_motion_parameters(c, "sigma_dd=0.2,alpha3=0.5").ok());
  EXPECT_EQ(c.eliazar_parr.sigma_dd, 0.2);
  EXPECT_EQ(c.odometry.alpha3, 0.5);
  EXPECT_EQ(c.eliazar_parr.sigma_tt, EliazarParrConfig{}.sigma_tt);  // the others keep their defaults
  for (const char* bad : {"sigma_dd", "sigma_dd=", "sigma_dd=0.2x", "nope=1", "sigma_dd=-1", "=1"}) {
    const auto st = apply_motion_parameters(c, bad);
    ASSERT_FALSE(st.ok()) << bad;
    EXPECT_EQ(st.error().code, ErrorCode::kUsage) << bad;
    EXPECT_NE(st.error().message.find("--motion-noise"), std::string::npos) << st.error().message;
  }
}

TEST(MotionParameters, ModelsSampleWithTheConfiguredSpread) {
  MotionNoiseConfig c;
  c.eliazar_parr.sigma_dd = 0.3, c.odometry.alpha3 = 0.09;
  for (const char* name : {"eliazar-parr", "odometry"}) {
    const auto model = make_motion_model(name, c);
    ASSERT_NE(model, nullptr);
    std::mt19937_64 rng(7);
    double sum = 0.0, sum2 = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double x = model->sample({}, {1.0, 0.0, 0.0}, rng).x;
      sum += x, sum2 += x * x;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(sd, 0.3, 0.015) << name;  // default models: 0.10 and sqrt(0.02) = 0.14
  }
  EXPECT_EQ(make_motion_model("ackermann", c), nullptr);
}

class MotionYamlTest : public ::testing::Test {
 protected:
  Result<formats::MotionYaml> read(const std::string& text) {
    std::ofstream(dir_ / "motion.yaml") << text;
    return formats::read_motion_yaml(dir_ / "motion.yaml", motion_parameter_names(), motion_model_names());
  }
  testing::TempDir dir_{"motion_yaml_test"};
};

TEST_F(MotionYamlTest, ReadsModelAndParameters) {
  const auto m = read("# fitted\nmodel: odometry\nalpha1: 0.05\nalpha3: 0.2\n");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->model, "odometry");
  ASSERT_EQ(m->parameters.size(), 2u);
  EXPECT_EQ(m->parameters[1].first, "alpha3");
  EXPECT_EQ(m->parameters[1].second, 0.2);
  EXPECT_TRUE(read("").ok());
}

TEST_F(MotionYamlTest, BadFilesNameFileAndLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"sigma_dd: 0.1\nsigma_xx: 2\n", "line 2"},     // unknown parameter
      {"sigma_dd: fast\n", "line 1"},                 // not a number
      {"model: ackermann\n", "line 1"},               // unknown model
      {"sigma_dd: [1, 2\n", "line"},                  // syntax
      {"- sigma_dd\n", "mapping"},                    // not a mapping
      {"sigma_dd: .nan\n", "not finite"}};
  for (const auto& [text, place] : cases) {
    const auto m = read(text);
    ASSERT_FALSE(m.ok()) << text;
    EXPECT_EQ(m.error().code, ErrorCode::kBadInput) << text;
    EXPECT_NE(m.error().message.find("motion.yaml"), std::string::npos) << m.error().message;
    EXPECT_NE(m.error().message.find(place), std::string::npos) << m.error().message;
  }
  EXPECT_FALSE(formats::read_motion_yaml(dir_ / "missing.yaml", motion_parameter_names(), motion_model_names()).ok());
}

TEST_F(MotionYamlTest, WritesWhatItReadsToTheLastBit) {
  const formats::MotionYaml written{"eliazar-parr", {{"sigma_dd", 0.1 / 3.0}, {"mu_tt", -1e-7}, {"sigma_tt", 0.048167107383093787}}};
  ASSERT_TRUE(formats::write_motion_yaml(dir_ / "written.yaml", written, std::vector<std::string>{"a comment"}).ok());
  const auto m = formats::read_motion_yaml(dir_ / "written.yaml", motion_parameter_names(), motion_model_names());
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->model, written.model);
  EXPECT_EQ(m->parameters, written.parameters);
  // Into a folder that does not exist: an error naming the file, nothing written.
  EXPECT_FALSE(formats::write_motion_yaml(dir_ / "no_such" / "motion.yaml", written).ok());
}

}  // namespace
}  // namespace texgrid::localize
