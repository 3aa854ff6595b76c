#include "localize/core/motion_fit.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace texgrid::localize {
namespace {

using formats::Pose2;
using formats::wrap_angle;

/// One noise term: residual y_i ~ N(a*m1_i + b*m2_i, p*v1_i + q*v2_i) with known regressors.
struct Term {
  std::string name;
  std::string mean_names[2], variance_names[2];  ///< parameter names (empty mean names: zero mean)
  bool variance_is_std = false;                  ///< Eliazar-Parr stores sqrt(p), the odometry model p
  std::vector<double> y, m1, m2, v1, v2;
  void add(double residual, double mean1, double mean2, double var1, double var2) {
    if (var1 <= 0.0 && var2 <= 0.0) return;  // the model leaves no room for noise here
    y.push_back(residual), m1.push_back(mean1), m2.push_back(mean2), v1.push_back(var1), v2.push_back(var2);
  }
};

struct TermParameters {
  double a = 0.0, b = 0.0, p = 0.0, q = 0.0;
};

// A floor on the variance coefficients: the likelihood is unbounded when a term's residuals vanish.
constexpr double kMinVarianceCoefficient = 1e-14;

double term_log_likelihood(const Term& term, const TermParameters& k) {
  double ll = 0.0;
  for (std::size_t i = 0; i < term.y.size(); ++i) {
    const double v = k.p * term.v1[i] + k.q * term.v2[i];
    const double r = term.y[i] - k.a * term.m1[i] - k.b * term.m2[i];
    if (v <= 0.0) return -std::numeric_limits<double>::infinity();
    ll += -0.5 * (std::log(2.0 * M_PI * v) + r * r / v);
  }
  return ll;
}

/// Weighted least squares of the mean given the variances (minimum-norm where a regressor is
/// absent, e.g. no step turns).
void fit_mean(const Term& term, TermParameters& k) {
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < term.y.size(); ++i) {
    const double w = 1.0 / (k.p * term.v1[i] + k.q * term.v2[i]);
    const Eigen::Vector2d x(term.m1[i], term.m2[i]);
    A += w * x * x.transpose();
    rhs += w * term.y[i] * x;
  }
  const Eigen::Vector2d ab = A.completeOrthogonalDecomposition().solve(rhs);
  k.a = ab.x(), k.b = ab.y();
}

/// One EM step for the variance components: y = mean + u + w, u ~ N(0, p*v1), w ~ N(0, q*v2).
/// E-step: E[u^2 | y] = (p v1 r / v)^2 + p v1 (1 - p v1 / v); M-step: p = mean of E[u^2]/v1.
void em_variance_step(const Term& term, TermParameters& k) {
  double sum_p = 0.0, sum_q = 0.0;
  std::size_t n_p = 0, n_q = 0;
  for (std::size_t i = 0; i < term.y.size(); ++i) {
    const double vu = k.p * term.v1[i], vw = k.q * term.v2[i], v = vu + vw;
    const double r = term.y[i] - k.a * term.m1[i] - k.b * term.m2[i];
    if (term.v1[i] > 0.0) {
      sum_p += ((vu * r / v) * (vu * r / v) + vu * (1.0 - vu / v)) / term.v1[i];
      ++n_p;
    }
    if (term.v2[i] > 0.0) {
      sum_q += ((vw * r / v) * (vw * r / v) + vw * (1.0 - vw / v)) / term.v2[i];
      ++n_q;
    }
  }
  if (n_p > 0) k.p = std::max(sum_p / double(n_p), kMinVarianceCoefficient);
  if (n_q > 0) k.q = std::max(sum_q / double(n_q), kMinVarianceCoefficient);
}

/// The model's terms from the samples; `skipped` counts steps without motion.
Result<std::vector<Term>> make_terms(std::string_view model, std::span<const MotionSample> samples,
                                     const MotionFitConfig& config, std::size_t& skipped) {
  std::vector<Term> terms;
  if (model == "eliazar-parr") {
    terms = {{"along", {"mu_dd", "mu_dt"}, {"sigma_dd", "sigma_dt"}, true, {}, {}, {}, {}, {}},
             {"across", {"mu_cd", "mu_ct"}, {"sigma_cd", "sigma_ct"}, true, {}, {}, {}, {}, {}},
             {"turn", {"mu_td", "mu_tt"}, {"sigma_td", "sigma_tt"}, true, {}, {}, {}, {}, {}}};
  } else if (model == "odometry") {
    terms = {{"rotation", {"", ""}, {"alpha1", "alpha2"}, false, {}, {}, {}, {}, {}},
             {"translation", {"", ""}, {"alpha3", "alpha4"}, false, {}, {}, {}, {}, {}}};
  } else {
    return Error{ErrorCode::kUsage, fmt::format("unknown motion model '{}'", model)};
  }
  skipped = 0;
  for (const auto& s : samples) {
    const Pose2& o = s.odometry;
    const Pose2& r = s.reference;
    // The increment the noise's spread is a function of (MotionFitConfig::spreads_from_reference).
    const Pose2& given = config.spreads_from_reference ? r : o;
    if (std::hypot(given.x, given.y) < config.min_translation_m && std::abs(given.yaw) < config.min_rotation_rad) {
      ++skipped;
      continue;
    }
    if (model == "eliazar-parr") {
      // Both increments as turn T/2, move D along and C across, turn T/2 (motion_model.cpp); the
      // change of coordinates has unit Jacobian, so the density is the same in either.
      const auto split = [](const Pose2& p, double& d, double& c) {
        const double ch = std::cos(p.yaw / 2.0), sh = std::sin(p.yaw / 2.0);
        d = ch * p.x + sh * p.y;
        c = -sh * p.x + ch * p.y;
      };
      double D = 0, C = 0, d = 0, c = 0, Dg = 0, Cg = 0;
      split(o, D, C);
      split(r, d, c);
      split(given, Dg, Cg);
      const double T = given.yaw, D2 = Dg * Dg, T2 = T * T;
      terms[0].add(d - D, Dg, T, D2, T2);
      terms[1].add(c - C, Dg, T, D2, T2);
      terms[2].add(wrap_angle(r.yaw - o.yaw), Dg, T, D2, T2);
    } else {
      // rot1, trans, rot2 (Probabilistic Robotics table 5.6) of the given increment and of the
      // other one; the sampler takes a step shorter than 1 mm as a pure turn (rot1 = 0) and a
      // reversal as a small rotation, so a drawn translation may be negative.
      const Pose2& other = config.spreads_from_reference ? o : r;
      const double trans = std::hypot(given.x, given.y);
      const bool moves = trans >= 1e-3;
      const double rot1 = moves ? std::atan2(given.y, given.x) : 0.0, rot2 = wrap_angle(given.yaw - rot1);
      double trans_other = std::hypot(other.x, other.y), rot1_other = moves ? std::atan2(other.y, other.x) : 0.0;
      if (std::abs(wrap_angle(rot1_other - rot1)) > M_PI / 2.0) {  // a negative drawn translation
        trans_other = -trans_other;
        rot1_other = wrap_angle(rot1_other + M_PI);
      }
      const double rot2_other = wrap_angle(other.yaw - rot1_other);
      // Residuals reference minus odometry whichever increment is given.
      const double sign = config.spreads_from_reference ? -1.0 : 1.0;
      const auto turn_size = [](double a) { return std::min(std::abs(a), std::abs(wrap_angle(a + M_PI))); };
      const double r1 = turn_size(rot1), r2 = turn_size(rot2), t2 = trans * trans;
      if (moves) terms[0].add(sign * wrap_angle(rot1_other - rot1), 0, 0, r1 * r1, t2);
      terms[0].add(sign * wrap_angle(rot2_other - rot2), 0, 0, r2 * r2, t2);
      terms[1].add(sign * (trans_other - trans), 0, 0, t2, r1 * r1 + r2 * r2);
    }
  }
  const std::size_t used = samples.size() - skipped;
  if (used < config.min_samples)
    return BadInput(fmt::format("{} of {} steps move (more than {} m or {} rad); the fit needs at least {}", used,
                                samples.size(), config.min_translation_m, config.min_rotation_rad, config.min_samples));
  for (const auto& t : terms) {
    if (t.y.empty()) return BadInput(fmt::format("no step informs the {} noise of the {} model", t.name, model));
  }
  double largest = 0.0;
  for (const auto& t : terms)
    for (double y : t.y) largest = std::max(largest, std::abs(y));
  if (largest < 1e-9) return BadInput("the reference increments equal the odometry increments: no noise to learn");
  return terms;
}

TermParameters parameters_of(const Term& term, const MotionNoiseConfig& noise) {
  const auto get = [&](const std::string& name) { return name.empty() ? 0.0 : motion_parameter(noise, name); };
  TermParameters k{get(term.mean_names[0]), get(term.mean_names[1]), get(term.variance_names[0]),
                   get(term.variance_names[1])};
  if (term.variance_is_std) k.p *= k.p, k.q *= k.q;
  return k;
}

TermResiduals standardized_residuals(const Term& term, const MotionNoiseConfig& noise) {
  TermResiduals residuals{term.name, {}};
  const TermParameters used = parameters_of(term, noise);
  for (std::size_t i = 0; i < term.y.size(); ++i)
    residuals.standardized.push_back((term.y[i] - used.a * term.m1[i] - used.b * term.m2[i]) /
                                     std::sqrt(used.p * term.v1[i] + used.q * term.v2[i]));
  return residuals;
}

}  // namespace

std::vector<MotionSample> motion_samples(std::span<const Pose2> odometry, std::span<const Pose2> reference) {
  std::vector<MotionSample> out;
  if (odometry.size() != reference.size()) return out;
  for (std::size_t i = 1; i < odometry.size(); ++i)
    out.push_back({formats::between(odometry[i], odometry[i - 1]), formats::between(reference[i], reference[i - 1])});
  return out;
}

Result<double> motion_log_likelihood(std::string_view model, std::span<const MotionSample> samples,
                                     const MotionNoiseConfig& noise, const MotionFitConfig& config) {
  std::size_t skipped = 0;
  auto terms = make_terms(model, samples, config, skipped);
  if (!terms) return terms.error();
  double ll = 0.0;
  for (const auto& t : *terms) ll += term_log_likelihood(t, parameters_of(t, noise));
  return ll;
}

Result<MotionFit> fit_motion_model(std::string_view model, std::span<const MotionSample> samples,
                                   const MotionNoiseConfig& start, const MotionFitConfig& config) {
  MotionFit fit;
  fit.model = std::string(model);
  auto terms = make_terms(model, samples, config, fit.samples_skipped);
  if (!terms) return terms.error();
  fit.samples_used = samples.size() - fit.samples_skipped;
  fit.config = start;
  for (const auto& term : *terms) {
    fit.start_log_likelihood += term_log_likelihood(term, parameters_of(term, start));
    // Start: zero mean, both variance coefficients at the moment estimate sum(y^2) / sum(v1 + v2).
    double yy = 0.0, vv = 0.0;
    for (std::size_t i = 0; i < term.y.size(); ++i) yy += term.y[i] * term.y[i], vv += term.v1[i] + term.v2[i];
    const double moment = std::max(yy / vv, kMinVarianceCoefficient);
    TermParameters k{0.0, 0.0, moment, moment};
    const bool with_mean = config.fit_bias && !term.mean_names[0].empty();
    double ll = term_log_likelihood(term, k);
    int iteration = 0;
    for (; iteration < config.max_iterations; ++iteration) {
      if (with_mean) fit_mean(term, k);
      em_variance_step(term, k);
      const double next = term_log_likelihood(term, k);
      const bool done = next - ll < config.tolerance * double(term.y.size());
      ll = next;
      if (done) break;
    }
    fit.iterations = std::max(fit.iterations, iteration + 1);
    fit.log_likelihood += ll;
    // Store the fitted values; a coefficient whose regressor is zero at every step keeps its start value.
    const auto informed = [&](const std::vector<double>& v) {
      return std::any_of(v.begin(), v.end(), [](double x) { return x != 0.0; });
    };
    const double values[4] = {k.a, k.b, term.variance_is_std ? std::sqrt(k.p) : k.p,
                              term.variance_is_std ? std::sqrt(k.q) : k.q};
    const std::vector<double>* regressors[4] = {&term.m1, &term.m2, &term.v1, &term.v2};
    const std::string* names[4] = {&term.mean_names[0], &term.mean_names[1], &term.variance_names[0],
                                   &term.variance_names[1]};
    for (int j = 0; j < 4; ++j) {
      if (names[j]->empty() || (j < 2 && !with_mean) || !informed(*regressors[j])) continue;
      if (auto st = set_motion_parameter(fit.config, *names[j], values[j]); !st) return st.error();
      fit.parameters.emplace_back(*names[j], values[j]);
    }
    fit.residuals.push_back(standardized_residuals(term, fit.config));
  }
  return fit;
}

Result<std::vector<TermResiduals>> motion_residuals(std::string_view model, std::span<const MotionSample> samples,
                                                    const MotionNoiseConfig& noise, const MotionFitConfig& config) {
  std::size_t skipped = 0;
  auto terms = make_terms(model, samples, config, skipped);
  if (!terms) return terms.error();
  std::vector<TermResiduals> out;
  for (const auto& t : *terms) out.push_back(standardized_residuals(t, noise));
  return out;
}

}  // namespace texgrid::localize
