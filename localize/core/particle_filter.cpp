#include "localize/core/particle_filter.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "localize/core/resample.hpp"

namespace texgrid::localize {

double log_sum_exp(const std::vector<double>& v) {
  const double m = v.empty() ? -std::numeric_limits<double>::infinity() : *std::max_element(v.begin(), v.end());
  if (!std::isfinite(m)) return m;
  double s = 0.0;
  for (double x : v) s += std::exp(x - m);
  return m + std::log(s);
}

ParticleFilter::ParticleFilter(ParticleFilterConfig config, const FreeSpace* free_space, std::uint64_t seed)
    : config_(config), free_space_(free_space), rng_(seed) {}

void ParticleFilter::reset(std::vector<formats::Pose2> poses) {
  poses_ = std::move(poses);
  log_w_.assign(poses_.size(), -std::log(double(poses_.size())));
  parents_.assign(poses_.size(), kNoParent);
  history_.clear();
  step_count_ = 0;
  log_w_slow_.reset(), log_w_fast_.reset(), log_w_mean_.reset();
  averaged_updates_ = 0;
  start_updates_left_ = 0;
  record_step();
}

void ParticleFilter::init_gaussian(const formats::Pose2& mean, const formats::Pose2& sigma,
                                   std::size_t candidates_per_particle) {
  const std::size_t n = config_.particles.initial_count();
  if (n == 0) throw std::invalid_argument("ParticleFilter: zero particles");
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<formats::Pose2> poses(n * std::max<std::size_t>(candidates_per_particle, 1));
  for (auto& p : poses) {
    const double dx = sigma.x * g(rng_), dy = sigma.y * g(rng_), dyaw = sigma.yaw * g(rng_);
    p = {mean.x + dx, mean.y + dy, formats::wrap_angle(mean.yaw + dyaw)};
  }
  reset(std::move(poses));
}

void ParticleFilter::init_uniform(std::size_t candidates_per_particle) {
  // As ROS amcl: a global start draws KLD's largest set; KLD shrinks it once the belief concentrates.
  const std::size_t n = config_.kld.enabled ? config_.particles.max_count() : config_.particles.initial_count();
  if (n == 0) throw std::invalid_argument("ParticleFilter: zero particles");
  if (free_space_ == nullptr) throw std::invalid_argument("ParticleFilter: global init needs the free space");
  std::vector<formats::Pose2> poses(n * std::max<std::size_t>(candidates_per_particle, 1));
  for (auto& p : poses) p = free_space_->sample(rng_);
  reset(std::move(poses));
  start_updates_left_ = config_.global_start.updates;
}

UpdateStats ParticleFilter::update(const formats::Pose2& delta, const MotionModel& motion,
                                   const SensorModel& sensor, const Observation& z) {
  // 1a) Draw each particle's new pose from P(x_t | p_x, a_t). Sequential: one seeded stream.
  const double scale = motion_scale();
  if (scale > 1.0) {
    // Widened: the sample's deviation from the reported motion, scaled (rotation commutes with it).
    for (auto& p : poses_) {
      const auto nominal = formats::compose(p, delta);
      const auto s = motion.sample(p, delta, rng_);
      p = {nominal.x + scale * (s.x - nominal.x), nominal.y + scale * (s.y - nominal.y),
           formats::wrap_angle(nominal.yaw + scale * formats::wrap_angle(s.yaw - nominal.yaw))};
    }
  } else {
    for (auto& p : poses_) p = motion.sample(p, delta, rng_);
  }
  auto stats = weigh_and_resample(sensor, z, true);
  stats.motion_scale = scale;
  return stats;
}

UpdateStats ParticleFilter::weigh_start(const SensorModel& sensor, const Observation& z) {
  if (step_count_ != 1) throw std::logic_error("ParticleFilter::weigh_start: only before the first update");
  return weigh_and_resample(sensor, z, false);
}

UpdateStats ParticleFilter::weigh_and_resample(const SensorModel& sensor, const Observation& z, bool new_step) {
  // 1b) Weight by P(y_t | p_x, M), in log space, in parallel.
  std::vector<double> log_lik(poses_.size());
  const auto batch = sensor.weigh_all(z, poses_, log_lik);
  if (!batch) weigh(sensor, z, log_lik);
  const bool delayed = batch && batch->skip_resampling;
  // The recovery averages start at the first update (a start set is wider than a tracking one)
  // and see the fit of the sampled poses, before any refinement below.
  if (!delayed && new_step) update_recovery(log_lik, sensor.terms(z));
  UpdateStats stats;
  if (new_step && start_updates_left_ > 0 && sensor.refines_global_start()) {
    const auto& g = config_.global_start;
    refine_poses(sensor, z, poses_, log_lik, g.refine, config_.threads);
    stats.refined = true;
    stats.likelihood_exponent =
        std::pow(std::clamp(g.first_exponent, 1e-6, 1.0), double(start_updates_left_) / double(g.updates));
    --start_updates_left_;
  }
  for (std::size_t i = 0; i < poses_.size(); ++i) log_w_[i] += stats.likelihood_exponent * log_lik[i];
  const double total = log_sum_exp(log_w_);
  if (!std::isfinite(total)) {
    log_w_.assign(poses_.size(), -std::log(double(poses_.size())));  // no information: stay uniform
  } else {
    for (auto& w : log_w_) w -= total;
  }
  stats.particles_weighted = poses_.size();
  double sum_sq = 0.0;
  for (double w : log_w_) sum_sq += std::exp(2.0 * w);
  stats.n_eff = 1.0 / sum_sq;
  stats.resampling_delayed = delayed;
  stats.zero_weight = batch ? batch->zero_weight : 0;
  if (new_step) {
    record_step();
  } else {  // the start set keeps its place as step 0, now weighted (no parents: it was drawn)
    history_.back().log_w = log_w_;
    std::iota(parents_.begin(), parents_.end(), 0u);
  }
  // 2) Resample n new particles (low variance, KLD-adaptive n, recovery injection).
  if (!delayed && stats.n_eff < config_.resample_neff_fraction * double(poses_.size())) {
    const auto r = resample();
    stats.resampled = true;
    stats.injected = r.injected;
    stats.inject_probability = r.inject_probability;
  }
  stats.particles_after = poses_.size();
  return stats;
}

void weigh_particles(const SensorModel& sensor, const Observation& z, std::span<const formats::Pose2> poses,
                     std::span<double> out, int threads) {
  const auto body = [&] {
    // Chunks of >= 512 particles: 1,000 particles still split over two threads, and the per-chunk
    // set-up (the model's beam selection) stays a small fraction of the work at 10,000.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, poses.size(), 512), [&](const auto& r) {
      sensor.log_likelihood(z, poses.subspan(r.begin(), r.size()), out.subspan(r.begin(), r.size()));
    });
  };
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(body);
  } else {
    body();
  }
}

void ParticleFilter::weigh(const SensorModel& sensor, const Observation& z, std::vector<double>& log_lik) const {
  weigh_particles(sensor, z, poses_, log_lik, config_.threads);
}

void ParticleFilter::update_recovery(const std::vector<double>& log_lik, double terms) {
  // w_avg: the likelihood averaged over the (weighted) particles, per observation term.
  std::vector<double> v(log_lik.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = log_w_[i] + log_lik[i];
  const double log_avg = log_sum_exp(v) / std::max(terms, 1.0);
  if (!std::isfinite(log_avg)) return;
  ++averaged_updates_;
  if (!log_w_slow_) {  // start both at the first average, so a later drop shows at once
    log_w_slow_ = log_avg, log_w_fast_ = log_avg, log_w_mean_ = log_avg;
    return;
  }
  // w += alpha (w_avg - w), in log space.
  const auto blend = [&](double log_w, double alpha) {
    const double a = std::log1p(-alpha) + log_w, b = std::log(alpha) + log_avg;
    const double m = std::max(a, b);
    return m + std::log(std::exp(a - m) + std::exp(b - m));
  };
  log_w_slow_ = blend(*log_w_slow_, config_.recovery.alpha_slow);
  log_w_fast_ = blend(*log_w_fast_, config_.recovery.alpha_fast);
  log_w_mean_ = blend(*log_w_mean_, std::max(config_.recovery.alpha_slow, 1.0 / double(averaged_updates_)));
}

double ParticleFilter::motion_scale() const {
  const auto& w = config_.widening;
  if (!w.enabled || !log_w_slow_ || !log_w_fast_) return 1.0;
  const double slow = w.running_mean && log_w_mean_ ? *log_w_mean_ : *log_w_slow_;
  const double drop = std::max(0.0, 1.0 - std::exp(*log_w_fast_ - slow));
  return 1.0 + (std::max(w.max_scale, 1.0) - 1.0) * drop;
}

ParticleFilter::ResampleResult ParticleFilter::resample() {
  ResampleResult result;
  if (config_.recovery.enabled && free_space_ != nullptr && log_w_slow_ && log_w_fast_) {
    result.inject_probability = std::max(0.0, 1.0 - std::exp(*log_w_fast_ - *log_w_slow_));
  }
  const auto& kld = config_.kld;
  const std::size_t count = kld.enabled ? std::max(config_.particles.max_count(), std::size_t(1))
                                        : config_.particles.initial_count();
  // Low-variance draws of the largest allowed set, taken in random order until the KLD bound
  // is met: any prefix is itself a fair sample.
  auto draws = low_variance_resample(weights(), count, rng_);  // poses_ == the recorded set here
  std::shuffle(draws.begin(), draws.end(), rng_);
  KldHistogram histogram(kld);
  std::vector<formats::Pose2> poses;
  std::vector<std::uint32_t> parents;
  poses.reserve(count), parents.reserve(count);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto index : draws) {
    if (result.inject_probability > 0.0 && u(rng_) < result.inject_probability) {
      poses.push_back(free_space_->sample(rng_));
      parents.push_back(kNoParent);
      ++result.injected;
    } else {
      poses.push_back(poses_[index]);
      parents.push_back(std::uint32_t(index));
    }
    histogram.add(poses.back());
    if (kld.enabled && poses.size() >= config_.particles.min_count() &&
        double(poses.size()) >= kld_bound(histogram.occupied_bins(), kld.epsilon, kld.delta)) {
      break;
    }
  }
  poses_ = std::move(poses);
  parents_ = std::move(parents);
  log_w_.assign(poses_.size(), -std::log(double(poses_.size())));
  return result;
}

void ParticleFilter::record_step() {
  Step step{poses_, parents_, log_w_};
  if (config_.keep_lineage || history_.empty()) {
    history_.push_back(std::move(step));
  } else {
    history_.back() = std::move(step);
  }
  ++step_count_;
  std::iota(parents_.begin(), parents_.end(), 0u);  // without resampling, each particle continues itself
}

std::vector<double> ParticleFilter::weights() const {
  const auto& log_w = history_.back().log_w;
  std::vector<double> w(log_w.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = std::exp(log_w[i]);
  const double s = std::accumulate(w.begin(), w.end(), 0.0);
  for (auto& x : w) x /= s;
  return w;
}

formats::Pose2 ParticleFilter::mean() const {
  const auto w = weights();
  const auto& poses_ = poses();
  double x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    x += w[i] * poses_[i].x, y += w[i] * poses_[i].y;
    c += w[i] * std::cos(poses_[i].yaw), s += w[i] * std::sin(poses_[i].yaw);
  }
  return {x, y, std::atan2(s, c)};
}

double ParticleFilter::weight_within(const formats::Pose2& center, double radius) const {
  const auto w = weights();
  const auto& poses_ = poses();
  double inside = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (std::hypot(poses_[i].x - center.x, poses_[i].y - center.y) <= radius) inside += w[i];
  }
  return inside;
}

std::vector<std::optional<formats::Pose2>> ParticleFilter::best_lineage() const {
  std::vector<std::optional<formats::Pose2>> out(history_.size());
  const auto& last = history_.back();
  std::uint32_t i = std::uint32_t(std::max_element(last.log_w.begin(), last.log_w.end()) - last.log_w.begin());
  for (std::size_t k = history_.size(); k-- > 0;) {
    out[k] = history_[k].poses[i];
    i = history_[k].parents[i];
    if (i == kNoParent) break;
  }
  return out;
}

}  // namespace texgrid::localize
