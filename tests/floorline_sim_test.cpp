// Issue 9's agreement target on a simulated run: the pseudo-scan from the simulated camera against
// the simulated laser where both see the same wall base (median |range error| <= 5% within 3 m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "localize/floorline/floorline.hpp"
#include "localize/floorline/floorline_debug.hpp"
#include "sim/robot_sim.hpp"
#include "sim/world_mesh.hpp"
#include "sim/world_yaml.hpp"

namespace texgrid::localize {
namespace {

TEST(FloorlineSim, PseudoScanAgreesWithTheLaserInTheLab) {
  auto world = sim::load_world(std::string(TEXGRID_SAMPLE_DATA) + "/worlds/lab.yaml");
  ASSERT_TRUE(world.ok()) << world.error().message;
  auto scene = render::TriangleScene::build(sim::build_world_mesh(*world), world->materials);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  sim::RobotConfig robot;
  robot.max_frames = 30;
  const sim::RobotRun run = sim::simulate_robot(*scene, world->lighting, world->waypoints, robot, 7);
  ASSERT_EQ(run.images.size(), run.log.images.size());
  ASSERT_EQ(run.images.size(), run.log.scans.size());
  std::vector<double> errors;  // every floorline reading within 3 m paired with a laser return
  int readings = 0, frames_compared = 0;
  for (std::size_t i = 0; i < run.images.size(); ++i) {
    const auto result = extract_floorline(run.images[i], robot.camera);
    const auto laser = laser_points_in_robot_frame(run.log.scans[i]);
    const auto agree = compare_with_laser(result.scan, laser);
    readings += static_cast<int>(result.scan.size());
    frames_compared += agree.compared > 0;
    errors.insert(errors.end(), agree.relative_errors.begin(), agree.relative_errors.end());
  }
  // The laser reaches 4 m in a 12 x 15 m room: only some frames see a wall base with both sensors.
  ASSERT_GE(frames_compared, 5);
  ASSERT_GE(errors.size(), 100u);
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2), errors.end());
  const double median = errors[errors.size() / 2];
  std::cout << "frames " << run.images.size() << " (" << frames_compared << " compared), readings " << readings
            << ", pairs " << errors.size() << ", median |rel err| " << median << "\n";
  EXPECT_LE(median, 0.05);
}

}  // namespace
}  // namespace texgrid::localize
