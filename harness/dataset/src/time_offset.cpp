#include "geoloc/harness/dataset/time_offset.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "geoloc/estimator/calibration.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/sources/estimator_config.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::harness {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double v, int digits = 3) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

struct Sighting {
  double time_s;       // frame time
  Eigen::Vector2d xy;  // undistorted normalised image coordinates
};

// Golden-section minimum of f on [a, b].
template <typename F>
double GoldenMin(F f, double a, double b, int iterations, double* at) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < iterations; ++i) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = f(x2);
    }
  }
  *at = f1 < f2 ? x1 : x2;
  return std::min(f1, f2);
}

// The GOI's bearings against the track at a time offset.
class Residual {
 public:
  Residual(const scenes::Scenario& s, std::vector<Sighting> sightings, const NavTimeline& nav,
           bool against_truth)
      : s_(s),
        sightings_(std::move(sightings)),
        nav_(nav),
        R_body_from_camera_(scenes::BodyFromCamera(s.camera)),
        against_truth_(against_truth) {}

  // Starts at the given offset: the yaw bias's basin (a 2-degree grid over
  // the circle) against the truth; the paper's calibration without. False
  // when there is no start.
  bool Start(double offset_s) {
    const std::vector<estimator::Bearing> b = Bearings(offset_s, nullptr);
    if (against_truth_) {
      double best = kInf;
      for (int i = -180; i < 180; i += 2) {
        const double c = MeanResidual(b, {s_.goi.p_in_nav.x(), s_.goi.p_in_nav.y(), i * M_PI / 180})
                             .squaredNorm();
        if (c < best) {
          best = c;
          start_ = {s_.goi.p_in_nav.x(), s_.goi.p_in_nav.y(), i * M_PI / 180};
        }
      }
      return std::isfinite(best);
    }
    const estimator::MeasurementNoise noise = NoiseModelFor(s_);
    const estimator::CalibrationResult cal =
        s_.maneuver == scenes::Maneuver::kOverflight
            ? estimator::CalibrateOverflight(b, R_body_from_camera_, noise,
                                             OverflightOptionsFor(s_))
            : estimator::CalibrateLoiter(b, R_body_from_camera_, noise, LoiterOptionsFor(s_));
    if (cal.status != estimator::Status::kOk) return false;
    goi_down_m_ = cal.calibration.goi_down_m();
    start_ = {cal.calibration.goi_ne_m.x(), cal.calibration.goi_ne_m.y(),
              cal.calibration.yaw_bias_rad};
    return true;
  }

  // Against the truth: |mean reprojection residual|^2 of the known GOI,
  // minimised over the yaw bias; the systematic part of the disagreement,
  // which noise (whatever its level) does not shift. Without: the weighted
  // mean squared residual, minimised over the GOI's north, east and the yaw
  // bias (Gauss-Newton), each bearing weighted by 1 / ((1 - w)^2 + w^2), w
  // its interpolation weight between two records: white noise on the
  // records has that share of its variance between them, which would
  // otherwise draw the minimum to half-record offsets. `scatter`, if set,
  // gets the mean squared residual about the mean (against the truth).
  double operator()(double offset_s, double* scatter = nullptr) const {
    std::vector<double> weights;
    const std::vector<estimator::Bearing> b = Bearings(offset_s, &weights);
    if (against_truth_) {
      auto cost = [&](double yaw_bias) {
        return MeanResidual(b, {start_.x(), start_.y(), yaw_bias}).squaredNorm();
      };
      double yaw_bias = start_.z();
      const double c =
          GoldenMin(cost, start_.z() - 5 * M_PI / 180, start_.z() + 5 * M_PI / 180, 50, &yaw_bias);
      if (scatter && std::isfinite(c)) {
        const Eigen::Vector3d x(start_.x(), start_.y(), yaw_bias);
        const Eigen::Vector2d mean = MeanResidual(b, x);
        double sum = 0.0;
        for (const estimator::Bearing& bearing : b)
          sum += (Reprojection(bearing, x) - mean).squaredNorm();
        *scatter = sum / static_cast<double>(b.size());
      }
      return c;
    }
    Eigen::Vector3d x = start_;
    double cost = Weighted(b, weights, x);
    for (int iteration = 0; iteration < 20 && std::isfinite(cost); ++iteration) {
      Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
      Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < b.size(); ++k) {
        const Eigen::Vector2d r = Reprojection(b[k], x);
        Eigen::Matrix<double, 2, 3> J;
        for (int i = 0; i < 3; ++i) {
          Eigen::Vector3d dx = Eigen::Vector3d::Zero();
          dx[i] = i < 2 ? 1e-4 : 1e-7;  // metres, radians
          J.col(i) = (Reprojection(b[k], x + dx) - r) / dx[i];
        }
        JtJ += weights[k] * J.transpose() * J;
        Jtr += weights[k] * J.transpose() * r;
      }
      const Eigen::Vector3d step = JtJ.ldlt().solve(-Jtr);
      if (!step.allFinite()) break;
      const double next = Weighted(b, weights, x + step);
      if (!(next < cost)) break;
      x += step;
      const bool converged = cost - next < 1e-12 * cost;
      cost = next;
      if (converged) break;
    }
    return cost;
  }

  int size() const { return static_cast<int>(sightings_.size()); }

 private:
  // The bearings at the offset, and each one's interpolation weight factor.
  std::vector<estimator::Bearing> Bearings(double offset_s, std::vector<double>* weights) const {
    std::vector<estimator::Bearing> bearings;
    bearings.reserve(sightings_.size());
    const std::vector<estimator::NavMeasurement>& records = nav_.samples();
    for (const Sighting& g : sightings_) {
      const double t = g.time_s + offset_s;
      estimator::Bearing b;
      b.nav = nav_.At(t);
      b.xy_image = g.xy;
      bearings.push_back(b);
      if (!weights) continue;
      const auto hi = std::upper_bound(
          records.begin(), records.end(), t,
          [](double time, const estimator::NavMeasurement& r) { return time < r.time_s; });
      double w = 0.0;
      if (hi != records.begin() && hi != records.end()) {
        w = (t - (hi - 1)->time_s) / (hi->time_s - (hi - 1)->time_s);
      }
      weights->push_back(1.0 / ((1 - w) * (1 - w) + w * w));
    }
    return bearings;
  }

  // xy - the projection of the GOI at x = (north, east, yaw bias) (its down
  // from the truth, or from the calibration); infinite behind the camera.
  Eigen::Vector2d Reprojection(const estimator::Bearing& b, const Eigen::Vector3d& x) const {
    geometry::Attitude att = b.nav.attitude;
    att.yaw_rad -= x.z();
    const Eigen::Vector3d goi(x.x(), x.y(), against_truth_ ? s_.goi.p_in_nav.z() : goi_down_m_);
    const Eigen::Vector3d c = R_body_from_camera_.transpose() *
                              geometry::RotationNavFromBody(att).transpose() *
                              (goi - b.nav.p_in_nav);
    if (!(c.z() > 0.0)) return Eigen::Vector2d::Constant(kInf);
    return b.xy_image - c.head<2>() / c.z();
  }

  Eigen::Vector2d MeanResidual(const std::vector<estimator::Bearing>& b,
                               const Eigen::Vector3d& x) const {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const estimator::Bearing& bearing : b) sum += Reprojection(bearing, x);
    return sum / static_cast<double>(b.size());
  }

  double Weighted(const std::vector<estimator::Bearing>& b, const std::vector<double>& w,
                  const Eigen::Vector3d& x) const {
    double sum = 0.0;
    for (size_t k = 0; k < b.size(); ++k) sum += w[k] * Reprojection(b[k], x).squaredNorm();
    return sum / static_cast<double>(b.size());
  }

  const scenes::Scenario& s_;
  std::vector<Sighting> sightings_;
  const NavTimeline& nav_;
  Eigen::Matrix3d R_body_from_camera_;
  bool against_truth_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();  // GOI north, east (m), yaw bias (rad)
  double goi_down_m_ = 0.0;                          // without truth: the calibration's
};

}  // namespace

std::string TimeOffsetSearchOptions::Check() const {
  if (!(half_range_s > 0.0 && half_range_s <= 60.0)) {
    return "TimeOffsetSearchOptions.half_range_s must be in (0, 60] s";
  }
  if (!(step_s >= 0.0 && step_s <= half_range_s)) {
    return "TimeOffsetSearchOptions.step_s must be in [0, half_range_s] s (0 = from the frames)";
  }
  if (max_bearings < 3) return "TimeOffsetSearchOptions.max_bearings must be >= 3";
  if (!(significance > 0.0)) return "TimeOffsetSearchOptions.significance must be > 0";
  return "";
}

TimeOffsetFit FitTimeOffset(const scenes::Scenario& scenario, const Observations& obs,
                            const NavTimeline& nav, double given_offset_s,
                            const TimeOffsetSearchOptions& options) {
  if (const std::string bad = options.Check(); !bad.empty()) throw scenes::InputError(bad);
  TimeOffsetFit fit;
  fit.given_offset_s = fit.best_offset_s = given_offset_s;
  fit.against_truth = obs.truth_known.points;
  const double lo = given_offset_s - options.half_range_s;
  const double hi = given_offset_s + options.half_range_s;
  fit.searched_from_s = lo;
  fit.searched_to_s = hi;
  if (scenario.camera.mount == scenes::CameraMountKind::kGimbal) {
    // The search moves the navigation states against the frames with one
    // fixed mount; a gimbal's angles would have to move with them.
    fit.message =
        "not checked: the time offset search takes a fixed mount, and this camera is a "
        "gimbal (camera.mount: gimbal)";
    return fit;
  }

  // The GOI sightings that stay within the log over the whole range, so
  // that every offset sees the same ones (none clamped to an end).
  const scenes::CameraModel camera(scenario.camera.intrinsics);
  const double first = nav.samples().front().time_s;
  const double last = nav.samples().back().time_s;
  std::vector<Sighting> all;
  std::vector<double> frame_dt;
  for (size_t k = 0; k < obs.frames.size(); ++k) {
    const FrameObservation& f = obs.frames[k];
    if (k > 0) frame_dt.push_back(f.time_s - obs.frames[k - 1].time_s);
    if (!f.goi.detected || f.time_s + lo < first || f.time_s + hi > last) continue;
    all.push_back({f.time_s, camera.NormalizedFromPixel(f.goi.measured_px)});
  }
  std::vector<Sighting> used;
  const size_t n = std::min(all.size(), static_cast<size_t>(options.max_bearings));
  for (size_t i = 0; i < n; ++i) used.push_back(all[i * all.size() / n]);
  fit.bearings = static_cast<int>(used.size());
  if (used.size() < 3) {
    fit.message = "not searched: " + std::to_string(used.size()) +
                  " GOI bearings lie within the log over offsets " + Num(lo) + " to " + Num(hi) +
                  " s (3 needed)";
    return fit;
  }
  std::nth_element(frame_dt.begin(), frame_dt.begin() + frame_dt.size() / 2, frame_dt.end());
  const double frame_interval = frame_dt.empty() ? 0.0 : frame_dt[frame_dt.size() / 2];
  const double step = options.step_s > 0.0
                          ? options.step_s
                          : std::min(0.05, frame_interval > 0.0 ? frame_interval / 5 : 0.05);

  Residual residual(scenario, std::move(used), nav, fit.against_truth);
  double scatter = 0.0;
  const double at_given =
      residual.Start(given_offset_s) ? residual(given_offset_s, &scatter) : kInf;
  if (!std::isfinite(at_given)) {
    fit.message = std::string("not searched: ") +
                  (fit.against_truth ? "the GOI's truth is behind a camera at the given offset"
                                     : "the calibration fails at the given offset");
    return fit;
  }
  double best = given_offset_s, best_cost = at_given;
  const int steps = static_cast<int>(std::ceil((hi - lo) / step));
  for (int i = 0; i <= steps; ++i) {
    const double t = std::min(hi, lo + i * step);
    const double c = residual(t);
    if (c < best_cost) {
      best = t;
      best_cost = c;
    }
  }
  double refined = best;
  const double c = GoldenMin([&](double t) { return residual(t); }, std::max(lo, best - step),
                             std::min(hi, best + step), 30, &refined);
  if (c < best_cost) {
    best = refined;
    best_cost = c;
  }
  fit.searched = true;
  fit.best_offset_s = best;
  fit.residual_at_given = at_given;
  fit.residual_at_best = best_cost;
  // Significance. Against the truth: the systematic residual at the given
  // offset against its standard error (n |mean|^2 / scatter, chi-square);
  // without: the drop in the weighted residual against its variance of the
  // mean (best / n).
  const double m = residual.size();
  const double z = fit.against_truth ? m * (at_given - best_cost) / std::max(scatter, 1e-300)
                                     : m * (at_given - best_cost) / std::max(best_cost, 1e-300);
  const double far = std::max(0.5 * frame_interval, step);
  fit.suggests_offset = z > options.significance && std::abs(best - given_offset_s) >= far;
  const std::string what =
      fit.against_truth
          ? "the GOI's bearings miss its truth by " + Num(std::sqrt(at_given) * 1e3) +
                " mrad on average with the given time offset of " + Num(given_offset_s, 4) +
                " s, " + Num(std::sqrt(best_cost) * 1e3) + " mrad with " + Num(best, 4) +
                " s (the scatter about the mean: " + Num(std::sqrt(scatter) * 1e3) + " mrad rms)"
          : "the GOI's bearings fit a common GOI to " + Num(std::sqrt(at_given) * 1e3) +
                " mrad (weighted rms) with the given time offset of " + Num(given_offset_s, 4) +
                " s, " + Num(std::sqrt(best_cost) * 1e3) + " mrad with " + Num(best, 4) + " s";
  fit.message = what + "; " + std::to_string(fit.bearings) + " bearings, offsets " + Num(lo, 4) +
                " to " + Num(hi, 4) + " s searched";
  if (fit.suggests_offset) {
    fit.message += ": they disagree with the track as a camera clock " +
                   Num(given_offset_s - best, 3) +
                   " s off the navigation log's would make them; if it is, rerun with "
                   "--time-offset " +
                   Num(best, 3);
  } else {
    fit.message += ": no significant offset";
  }
  return fit;
}

}  // namespace geoloc::harness
