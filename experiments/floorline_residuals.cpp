// The floor-boundary pseudo-scan against the map at the true poses of a robot run: how many
// beams each image gives, how far their end points fall from the nearest wall (against the
// per-beam sigma of eq. 7), how the beams' errors correlate along the fan, and how sharply the
// summed log-likelihood falls off around the true pose (beside the laser's, for the same run).
// Usage: floorline_residuals MAPDIR LOGDIR [--per-image]
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <string>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/map_server_reader.hpp"
#include "formats/robot_log.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/floorline/floorline_sensor_model.hpp"
#include "localize/laser/laser_models.hpp"

namespace {

using namespace texgrid;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: floorline_residuals MAPDIR LOGDIR [--per-image]\n";
    return 2;
  }
  auto map = formats::read_map_server(formats::floor_yaml(argv[1]));
  auto log = formats::read_robot_log(argv[2]);
  if (!map || !log) {
    std::cerr << (map ? log.error().message : map.error().message) << "\n";
    return 2;
  }
  const bool per_image = argc > 3 && std::string(argv[3]) == "--per-image";
  localize::FloorlineModelConfig config;
  config.likelihood_scale = 1.0;
  const localize::FloorlineSensorModel model(*map, config);
  localize::LaserModelConfig laser_config;
  laser_config.likelihood_scale = 1.0;
  const localize::LikelihoodFieldModel laser(*map, laser_config);
  const std::vector<float> distance = localize::distance_to_occupied(*map, config.max_distance_m);

  const localize::RayCaster caster(*map);
  std::vector<double> range_error[4];  // reading - ray-cast range at the true pose, by range 0-2, 2-4, 4-6, 6-8 m
  std::size_t outlier_short = 0, outlier_long = 0, outlier_near = 0;
  std::vector<double> d_near, sigma_near;
  double pair_num = 0.0, pair_den = 0.0;
  std::vector<double> counts, d_all, z_all, sigma_all, neighbour_products, neighbour_sq;
  // Log-likelihood drop from the true pose to poses 0.1 m aside / 3 deg turned, unscaled.
  std::vector<double> drop_fl, drop_fl_yaw, drop_laser, drop_laser_yaw, drop_fl_per_beam;
  for (const auto& frame : log->images) {
    const auto truth = localize::pose_at(log->groundtruth, frame.t, 0.05);
    if (!truth) continue;
    localize::Observation z;
    z.t = frame.t;
    z.camera = &frame;
    z.log = &*log;
    const auto beams = model.select(model.scan_for(z));
    counts.push_back(static_cast<double>(beams.size()));
    if (beams.empty()) continue;
    const double c = std::cos(truth->yaw), s = std::sin(truth->yaw);
    std::vector<double> clamped_d, normalized;
    for (const auto& r : beams) {
      const double ex = r.range_m * std::cos(r.bearing_rad), ey = r.range_m * std::sin(r.bearing_rad);
      const Eigen::Vector2i cell = map->world_to_cell({truth->x + c * ex - s * ey, truth->y + s * ex + c * ey});
      const double d = map->in_bounds(cell.x(), cell.y())
                           ? distance[static_cast<std::size_t>(cell.y()) * map->width + cell.x()]
                           : config.max_distance_m;
      const double sigma = model.beam_sigma(r);
      const double bearing = truth->yaw + r.bearing_rad;
      const double expected = caster.cast(truth->x, truth->y, std::cos(bearing), std::sin(bearing), 12.0);
      const auto bin = static_cast<std::size_t>(std::min(3.0, r.range_m / 2.0));
      if (std::abs(r.range_m - expected) < 1.5) {
        range_error[bin].push_back(r.range_m - expected);
        normalized.push_back((r.range_m - expected) / sigma);
      }
      if (d > 0.3) (expected > r.range_m + 1.5 ? outlier_short : expected < r.range_m - 1.5 ? outlier_long : outlier_near) += 1;
      d_all.push_back(d);
      if (r.range_m < 3.0) d_near.push_back(d), sigma_near.push_back(sigma);
      sigma_all.push_back(sigma);
      z_all.push_back(d / sigma);
      clamped_d.push_back(std::min(d, 0.5));
    }
    if (normalized.size() >= 2) {
      // Equicorrelation of one image's normalized range errors: ((sum u)^2 - sum u^2) / ((n - 1) sum u^2).
      double sum = 0.0, sum_sq = 0.0;
      for (double u : normalized) sum += u, sum_sq += u * u;
      if (sum_sq > 0.0) {
        pair_num += sum * sum - sum_sq;
        pair_den += static_cast<double>(normalized.size() - 1) * sum_sq;
      }
    }
    if (per_image) {
      std::size_t far = 0;
      std::string where;
      for (std::size_t k = 0; k < beams.size(); ++k)
        if (clamped_d[k] > 0.3) ++far, where += fmt::format(" {:.0f}@{:.1f}m", beams[k].bearing_rad * 180.0 / M_PI, beams[k].range_m);
      fmt::print("t {:.1f}: {} beams, {} beyond 0.3 m:{}\n", frame.t, beams.size(), far, where);
    }
    for (std::size_t k = 1; k < clamped_d.size(); ++k) neighbour_products.push_back(clamped_d[k] * clamped_d[k - 1]);
    for (double v : clamped_d) neighbour_sq.push_back(v * v);
    const double base = model.score(beams, *truth);
    double worst = 0.0, worst_yaw = 0.0;
    for (int k = 0; k < 8; ++k) {
      const double a = k * M_PI / 4;
      const formats::Pose2 p{truth->x + 0.1 * std::cos(a), truth->y + 0.1 * std::sin(a), truth->yaw};
      worst += (base - model.score(beams, p)) / 8.0;
    }
    for (double dyaw : {-3.0, 3.0}) {
      const formats::Pose2 p{truth->x, truth->y, truth->yaw + dyaw * M_PI / 180.0};
      worst_yaw += (base - model.score(beams, p)) / 2.0;
    }
    drop_fl.push_back(worst);
    drop_fl_yaw.push_back(worst_yaw);
    drop_fl_per_beam.push_back(worst / static_cast<double>(beams.size()));
  }
  for (const auto& scan : log->scans) {
    const auto truth = localize::pose_at(log->groundtruth, scan.t, 0.05);
    if (!truth) continue;
    localize::Observation z;
    z.t = scan.t;
    z.laser = &scan;
    z.log = &*log;
    std::vector<formats::Pose2> poses{*truth};
    for (int k = 0; k < 8; ++k) {
      const double a = k * M_PI / 4;
      poses.push_back({truth->x + 0.1 * std::cos(a), truth->y + 0.1 * std::sin(a), truth->yaw});
    }
    poses.push_back({truth->x, truth->y, truth->yaw - 3.0 * M_PI / 180.0});
    poses.push_back({truth->x, truth->y, truth->yaw + 3.0 * M_PI / 180.0});
    std::vector<double> ll(poses.size());
    laser.log_likelihood(z, poses, ll);
    double w = 0.0;
    for (int k = 1; k <= 8; ++k) w += (ll[0] - ll[k]) / 8.0;
    drop_laser.push_back(w);
    drop_laser_yaw.push_back(ll[0] - 0.5 * (ll[9] + ll[10]));
  }
  const double mean_count = std::accumulate(counts.begin(), counts.end(), 0.0) / std::max<double>(1, counts.size());
  fmt::print("images {}: beams per image mean {:.1f}, min {:.0f}, 10% {:.0f}, median {:.0f}, max {:.0f}\n",
             counts.size(), mean_count, quantile(counts, 0.0), quantile(counts, 0.1), quantile(counts, 0.5),
             quantile(counts, 1.0));
  fmt::print("beam sigma [m]: median {:.3f}, 90% {:.3f}\n", quantile(sigma_all, 0.5), quantile(sigma_all, 0.9));
  fmt::print("distance to wall at the true pose [m]: median {:.3f}, 75% {:.3f}, 90% {:.3f}, 95% {:.3f}\n",
             quantile(d_all, 0.5), quantile(d_all, 0.75), quantile(d_all, 0.9), quantile(d_all, 0.95));
  std::size_t over3 = 0;
  for (double v : z_all) over3 += v > 3.0;
  fmt::print("d / sigma: median {:.2f}, 90% {:.2f}; beyond 3 sigma {:.1f}%\n", quantile(z_all, 0.5),
             quantile(z_all, 0.9), 100.0 * static_cast<double>(over3) / std::max<double>(1, z_all.size()));
  for (std::size_t b = 0; b < 4; ++b) {
    const auto& e = range_error[b];
    const double mean = std::accumulate(e.begin(), e.end(), 0.0) / std::max<double>(1, e.size());
    fmt::print("range {}-{} m: {} beams within 1.5 m of the ray-cast range, reading - ray cast: mean {:+.3f}, median {:+.3f} m\n",
               2 * b, 2 * b + 2, e.size(), mean, quantile(e, 0.5));
  }
  fmt::print("beams farther than 0.3 m from a wall: {} short of the ray-cast wall by > 1.5 m, {} beyond it, {} within\n",
             outlier_short, outlier_long, outlier_near);
  fmt::print("readings within 3 m: {}, sigma median {:.3f}; distance to wall median {:.3f}, 75% {:.3f}, 90% {:.3f}\n",
             d_near.size(), quantile(sigma_near, 0.5), quantile(d_near, 0.5), quantile(d_near, 0.75), quantile(d_near, 0.9));
  const double rho = pair_num / std::max(1e-12, pair_den);
  const double n_typ = quantile(counts, 0.5);
  fmt::print("normalized range errors within an image: mean pairwise correlation {:.3f}; at the median {:.0f} beams "
             "n_eff = n / (1 + (n - 1) rho) = {:.1f}, n_eff / n = {:.3f}\n",
             rho, n_typ, n_typ / (1.0 + (n_typ - 1.0) * rho), 1.0 / (1.0 + (n_typ - 1.0) * rho));
  const double mean_sq = std::accumulate(neighbour_sq.begin(), neighbour_sq.end(), 0.0) / std::max<double>(1, neighbour_sq.size());
  const double mean_prod = std::accumulate(neighbour_products.begin(), neighbour_products.end(), 0.0) /
                           std::max<double>(1, neighbour_products.size());
  fmt::print("neighbouring beams' |d| (clamped 0.5 m): E[d_k d_k+1] / E[d^2] = {:.2f}\n", mean_prod / mean_sq);
  fmt::print("unscaled log-likelihood drop, true pose -> 0.1 m aside: floorline median {:.1f} ({:.2f} per beam), "
             "laser median {:.1f}\n",
             quantile(drop_fl, 0.5), quantile(drop_fl_per_beam, 0.5), quantile(drop_laser, 0.5));
  fmt::print("unscaled log-likelihood drop, true pose -> 3 deg turned: floorline median {:.1f}, laser median {:.1f}\n",
             quantile(drop_fl_yaw, 0.5), quantile(drop_laser_yaw, 0.5));
  return 0;
}
