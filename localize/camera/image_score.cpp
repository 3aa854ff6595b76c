#include "localize/camera/image_score.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

namespace texgrid::localize {

cv::Mat normalize_channels(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("normalize_channels: expected CV_8UC3");
  cv::Mat f;
  bgr.convertTo(f, CV_32FC3);
  cv::Scalar mean, stddev;
  cv::meanStdDev(f, mean, stddev);
  cv::Mat out(f.size(), CV_32FC3);
  const float m[3] = {float(mean[0]), float(mean[1]), float(mean[2])};
  float inv[3];
  for (int c = 0; c < 3; ++c) inv[c] = stddev[c] > 1e-6 ? float(1.0 / stddev[c]) : 0.0f;
  for (int r = 0; r < f.rows; ++r) {
    const auto* src = f.ptr<cv::Vec3f>(r);
    auto* dst = out.ptr<cv::Vec3f>(r);
    for (int col = 0; col < f.cols; ++col)
      for (int c = 0; c < 3; ++c) dst[col][c] = (src[col][c] - m[c]) * inv[c];
  }
  return out;
}

double squared_l2(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != CV_32FC3 || b.type() != CV_32FC3)
    throw std::invalid_argument("squared_l2: expected two CV_32FC3 images of one size");
  const double n = cv::norm(a, b, cv::NORM_L2);
  return n * n;
}

namespace {

/// Per-channel sums over the mask's pixels, read in the render's own pixel type (no float copy).
struct MaskedSums {
  std::array<double, 3> sa{}, sb{}, saa{}, sbb{}, sab{};
  double n = 0.0;
};

template <typename Pixel>
MaskedSums masked_sums(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  MaskedSums s;
  for (int r = 0; r < a.rows; ++r) {
    const auto* pa = a.ptr<Pixel>(r);
    const auto* pb = b.ptr<cv::Vec3f>(r);
    const auto* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < a.cols; ++c) {
      if (m[c] == 0) continue;
      s.n += 1.0;
      for (int ch = 0; ch < 3; ++ch) {
        const double x = pa[c][ch], y = pb[c][ch];
        s.sa[ch] += x, s.sb[ch] += y, s.saa[ch] += x * x, s.sbb[ch] += y * y, s.sab[ch] += x * y;
      }
    }
  }
  return s;
}

/// A one-pixel rim around `bgr`: each rim pixel is the nearest known pixel inward along its row or
/// column; where that whole line is masked, the nearest such value along the rim itself.
cv::Mat known_rim(const cv::Mat& bgr, const cv::Mat& mask) {
  const int rows = bgr.rows, cols = bgr.cols;
  const auto first_known = [&](int r, int c, int dr, int dc) -> std::optional<cv::Vec3b> {
    for (; r >= 0 && r < rows && c >= 0 && c < cols; r += dr, c += dc)
      if (mask.at<uchar>(r, c) == 0) return bgr.at<cv::Vec3b>(r, c);
    return std::nullopt;
  };
  // The rim clockwise from the top-left corner, corners taking their neighbour's value.
  std::vector<cv::Point> at;
  std::vector<std::optional<cv::Vec3b>> value;
  const auto add = [&](int r, int c, std::optional<cv::Vec3b> v) { at.emplace_back(c + 1, r + 1), value.push_back(v); };
  for (int c = 0; c < cols; ++c) add(-1, c, first_known(0, c, 1, 0));
  for (int r = 0; r < rows; ++r) add(r, cols, first_known(r, cols - 1, 0, -1));
  for (int c = cols - 1; c >= 0; --c) add(rows, c, first_known(rows - 1, c, -1, 0));
  for (int r = rows - 1; r >= 0; --r) add(r, -1, first_known(r, 0, 0, 1));
  const int n = int(value.size());
  const auto known = std::find_if(value.begin(), value.end(), [](const auto& v) { return v.has_value(); });
  cv::Mat rimmed(rows + 2, cols + 2, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr.copyTo(rimmed(cv::Rect(1, 1, cols, rows)));
  if (known == value.end()) return rimmed;  // nothing known: nothing to inpaint from
  for (int k = 0; k < n; ++k) {
    int d = 0;
    while (!value[(k + d) % n] && !value[(k - d + n) % n]) ++d;
    rimmed.at<cv::Vec3b>(at[k]) = value[(k + d) % n] ? *value[(k + d) % n] : *value[(k - d + n) % n];
  }
  rimmed.at<cv::Vec3b>(0, 0) = rimmed.at<cv::Vec3b>(0, 1);
  rimmed.at<cv::Vec3b>(0, cols + 1) = rimmed.at<cv::Vec3b>(0, cols);
  rimmed.at<cv::Vec3b>(rows + 1, 0) = rimmed.at<cv::Vec3b>(rows + 1, 1);
  rimmed.at<cv::Vec3b>(rows + 1, cols + 1) = rimmed.at<cv::Vec3b>(rows + 1, cols);
  return rimmed;
}

}  // namespace

const char* gap_scoring_name(GapScoring gaps) { return gaps == GapScoring::kMask ? "mask" : "inpaint"; }

double masked_squared_l2(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  if (a.size() != b.size() || a.size() != mask.size() || (a.type() != CV_8UC3 && a.type() != CV_32FC3) ||
      b.type() != CV_32FC3 || mask.type() != CV_8UC1)
    throw std::invalid_argument("masked_squared_l2: expected CV_8UC3 or CV_32FC3, CV_32FC3 and a CV_8UC1 mask of one size");
  // Per channel, sums over the mask; then sum (na - nb)^2 = n_a + n_b - 2 n rho in closed form,
  // where n_x is n for a channel that varies (0 for a constant one: it normalizes to 0).
  const MaskedSums s = a.type() == CV_8UC3 ? masked_sums<cv::Vec3b>(a, b, mask) : masked_sums<cv::Vec3f>(a, b, mask);
  const double n = s.n;
  const double pixels = double(a.rows) * double(a.cols);
  if (n < 2.0) return 6.0 * pixels;
  double l2 = 0.0;
  for (int ch = 0; ch < 3; ++ch) {
    const double mean_a = s.sa[ch] / n, mean_b = s.sb[ch] / n;
    const double var_a = s.saa[ch] / n - mean_a * mean_a, var_b = s.sbb[ch] / n - mean_b * mean_b;
    const bool varies_a = var_a > 1e-9, varies_b = var_b > 1e-9;
    l2 += (varies_a ? n : 0.0) + (varies_b ? n : 0.0);
    if (varies_a && varies_b) {
      const double cov = s.sab[ch] / n - mean_a * mean_b;
      l2 -= 2.0 * n * std::clamp(cov / std::sqrt(var_a * var_b), -1.0, 1.0);
    }
  }
  return std::max(l2, 0.0) * pixels / n;
}

cv::Mat scoring_image(const cv::Mat& camera_bgr, const CameraScoreConfig& config) {
  if (camera_bgr.empty() || camera_bgr.type() != CV_8UC3) throw std::invalid_argument("scoring_image: expected CV_8UC3");
  cv::Mat small;
  cv::resize(camera_bgr, small, cv::Size(config.width, config.height), 0, 0, cv::INTER_AREA);
  return normalize_channels(small);
}

cv::Mat inpaint_navier_stokes(const cv::Mat& bgr, const cv::Mat& mask, double radius_px) {
  // OpenCV's INPAINT_NS reads the masked pixels' own values for holes that touch the image's
  // border (a window or an unmapped ceiling at the top of a render comes out black). So holes get
  // a known margin of two pixels first (known_rim, replicated) and the result is cropped back.
  constexpr int kMargin = 2;
  const int rows = bgr.rows, cols = bgr.cols;
  cv::Mat padded, padded_mask(rows + 2 * kMargin, cols + 2 * kMargin, CV_8UC1, cv::Scalar(0)), out;
  cv::copyMakeBorder(known_rim(bgr, mask), padded, kMargin - 1, kMargin - 1, kMargin - 1, kMargin - 1,
                     cv::BORDER_REPLICATE);
  mask.copyTo(padded_mask(cv::Rect(kMargin, kMargin, cols, rows)));
  cv::inpaint(padded, padded_mask, out, radius_px, cv::INPAINT_NS);
  return out(cv::Rect(kMargin, kMargin, cols, rows)).clone();
}

cv::Mat inpainted(const render::VoxelView& view, const CameraScoreConfig& config) {
  if (view.textured == view.pixels()) return view.color;
  return inpaint_navier_stokes(view.color, view.classes != std::uint8_t(render::PixelClass::kTextured),
                               config.inpaint_radius_px);
}

ParticleScore classify(const render::VoxelView& view, const CameraScoreConfig& config) {
  ParticleScore s;
  const double n = double(std::max<std::size_t>(view.pixels(), 1));
  s.missing_texture = double(view.missing_texture) / n;
  s.missing_occupancy = double(view.missing_occupancy) / n;
  s.zero_weight = s.missing_occupancy > config.max_missing_occupancy;
  return s;
}

void score(ParticleScore& s, const render::VoxelView& view, const cv::Mat& camera_normalized,
           const CameraScoreConfig& config) {
  if (s.zero_weight) return;
  if (config.gaps == GapScoring::kMask)
    s.l2_squared = masked_squared_l2(view.color, camera_normalized, view.classes == std::uint8_t(render::PixelClass::kTextured));
  else
    s.l2_squared = squared_l2(normalize_channels(inpainted(view, config)), camera_normalized);
  s.scored = true;
}

const char* temperature_name(Temperature t) {
  return t == Temperature::kConstant ? "constant" : t == Temperature::kEffectiveSampleSize ? "ess" : "run-ess";
}

double log_weight(const ParticleScore& s, double sigma2) {
  if (s.zero_weight) return -std::numeric_limits<double>::infinity();
  return -s.l2_squared / (2.0 * sigma2);
}

double log_weight(const ParticleScore& s, const CameraScoreConfig& config) { return log_weight(s, config.sigma2); }

std::optional<double> sigma2_for_effective_sample_size(std::span<const double> l2, double target_fraction) {
  if (l2.size() < 2) return std::nullopt;
  const auto [lo_it, hi_it] = std::minmax_element(l2.begin(), l2.end());
  const double lowest = *lo_it, range = *hi_it - *lo_it;
  if (!(range > 0.0) || !std::isfinite(range)) return std::nullopt;
  const double n = double(l2.size());
  const double target = std::clamp(target_fraction * n, 1.0, n);
  // beta = 1 / (2 sigma^2); weights exp(-beta (l2 - min)) so the best weighs 1.
  const auto ess = [&](double beta) {
    double sum = 0.0, sum_sq = 0.0;
    for (const double v : l2) {
      const double w = std::exp(-beta * (v - lowest));
      sum += w, sum_sq += w * w;
    }
    return sum * sum / sum_sq;
  };
  double lo = 0.0, hi = 1.0 / range;
  for (int k = 0; k < 200 && ess(hi) > target; ++k) lo = hi, hi *= 2.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ess(mid) > target ? lo : hi) = mid;
  }
  return 1.0 / (2.0 * hi);
}

double update_sigma2(std::span<const ParticleScore> scores, const CameraScoreConfig& config) {
  if (config.temperature == Temperature::kConstant) return config.sigma2;
  std::vector<double> l2;
  l2.reserve(scores.size());
  for (const auto& s : scores)
    if (s.scored && !s.zero_weight) l2.push_back(s.l2_squared);
  return sigma2_for_effective_sample_size(l2, config.target_ess_fraction).value_or(config.sigma2);
}

bool delays_resampling(std::span<const ParticleScore> scores, const CameraScoreConfig& config) {
  std::size_t over = 0;
  for (const auto& s : scores) over += s.missing_texture > config.missing_texture_t1 ? 1 : 0;
  return double(over) > config.delayed_t2 * double(scores.size());
}

}  // namespace texgrid::localize
