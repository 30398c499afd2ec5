#include "filter/range_offset_estimator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace lidarmap::filter {

namespace {

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

Status RangeOffsetEstimator::validate(const RangeOffsetEstimatorOptions& o) {
  if (o.min_points < 10) return Status::failure("range offset: min_points must be >= 10");
  if (!(o.min_span > 0.0 && o.min_span < M_PI))
    return Status::failure("range offset: min_span must be in (0, pi) rad");
  if (!(o.max_incidence > 0.0 && o.max_incidence < M_PI / 2))
    return Status::failure("range offset: max_incidence must be in (0, pi/2) rad");
  if (!(o.max_offset > 0.0) || !(o.max_offset <= o.limit))
    return Status::failure("range offset: max_offset must be in (0, limit]");
  if (!(o.max_deviation > 0.0) || !(o.max_rms > 0.0) || !(o.limit > 0.0) || !(o.limit <= 0.5) ||
      !(o.window > 0.0) || !(o.ready_information > 0.0))
    return Status::failure("range offset: max_deviation, max_rms, window and ready_information "
                           "must be positive, limit in (0, 0.5] m");
  return Status::success();
}

RangeOffsetEstimator::RangeOffsetEstimator(RangeOffsetEstimatorOptions options)
    : options_(options) {
  const std::size_t bins = static_cast<std::size_t>(std::ceil(2.0 * options_.limit / kBin)) + 1;
  bin_information_.assign(bins, 0.0);
  bin_weighted_.assign(bins, 0.0);
}

double RangeOffsetEstimator::offset() const { return offset_; }

void RangeOffsetEstimator::update() {
  double total = 0.0;
  for (double w : bin_information_) total += w;
  if (total <= 0.0) return;
  // The weighted median's bin, then the weighted mean of the bins within the window of it.
  std::size_t median = 0;
  for (double acc = 0.0; median < bin_information_.size(); ++median) {
    acc += bin_information_[median];
    if (acc >= 0.5 * total) break;
  }
  const long reach = static_cast<long>(std::lround(options_.window / kBin));
  const long lo = std::max(0L, static_cast<long>(median) - reach);
  const long hi = std::min(static_cast<long>(bin_information_.size()) - 1,
                           static_cast<long>(median) + reach);
  double w = 0.0, wb = 0.0;
  for (long k = lo; k <= hi; ++k) {
    w += bin_information_[static_cast<std::size_t>(k)];
    wb += bin_weighted_[static_cast<std::size_t>(k)];
  }
  information_ = w;
  offset_ = w > 0.0 ? wb / w : 0.0;
}

double RangeOffsetEstimator::stddev() const {
  return information_ > 0.0 ? 1.0 / std::sqrt(information_)
                            : std::numeric_limits<double>::infinity();
}

int RangeOffsetEstimator::add(const LaserScan& scan) {
  int used = 0;
  const std::size_t n = scan.size();
  const double step = std::abs(static_cast<double>(scan.angle_increment));
  std::size_t i = 0;
  while (i < n) {
    if (!scan.valid(i)) {
      ++i;
      continue;
    }
    // A run of neighbouring readings without a jump (4 * r * step allows walls up to ~76 deg
    // oblique to the beam).
    std::size_t j = i + 1;
    while (j < n && scan.valid(j) &&
           std::abs(scan.ranges[j] - scan.ranges[j - 1]) < 0.05 + 4.0 * scan.ranges[j - 1] * step)
      ++j;
    if (static_cast<int>(j - i) >= options_.min_points) splitAndFit(scan, i, j, &used);
    i = j;
  }
  if (used > 0) update();
  return used;
}

void RangeOffsetEstimator::splitAndFit(const LaserScan& scan, std::size_t begin, std::size_t end,
                                       int* used) {
  if (static_cast<int>(end - begin) < options_.min_points) return;
  auto point = [&](std::size_t k) {
    const double a = scan.angle(k), r = scan.ranges[k];
    return Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
  };
  // Iterative end-point fit: split where a reading is farthest from the chord.
  const Eigen::Vector2d p0 = point(begin), p1 = point(end - 1);
  const Eigen::Vector2d dir = p1 - p0;
  const double len = dir.norm();
  if (len < 1e-6) return;
  const Eigen::Vector2d normal(-dir.y() / len, dir.x() / len);
  double worst = 0.0;
  std::size_t at = begin;
  for (std::size_t k = begin + 1; k + 1 < end; ++k) {
    const double dist = std::abs(normal.dot(point(k) - p0));
    if (dist > worst) {
      worst = dist;
      at = k;
    }
  }
  if (worst > options_.max_deviation) {
    splitAndFit(scan, begin, at, used);
    splitAndFit(scan, at + 1, end, used);
    return;
  }
  // The ends of a stretch are where mixed readings and corners are: leave two out on each side.
  Fit fit;
  if (!fitStretch(scan, begin + 2, end - 2, &fit)) return;
  const std::size_t bin = static_cast<std::size_t>(
      std::clamp(std::lround((fit.b + options_.limit) / kBin), 0L,
                 static_cast<long>(bin_information_.size()) - 1));
  bin_information_[bin] += fit.information;
  bin_weighted_[bin] += fit.information * fit.b;
  ++stretches_;
  ++*used;
}

bool RangeOffsetEstimator::fitStretch(const LaserScan& scan, std::size_t begin, std::size_t end,
                                      Fit* fit) {
  if (end <= begin || static_cast<int>(end - begin) < options_.min_points) return false;
  // The total-least-squares line of the points: normal angle alpha, distance d > 0.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<double> phi, rho;
  phi.reserve(end - begin);
  rho.reserve(end - begin);
  for (std::size_t k = begin; k < end; ++k) {
    phi.push_back(scan.angle(k));
    rho.push_back(scan.ranges[k]);
    mean += Eigen::Vector2d(rho.back() * std::cos(phi.back()), rho.back() * std::sin(phi.back()));
  }
  mean /= static_cast<double>(phi.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t k = 0; k < phi.size(); ++k) {
    const Eigen::Vector2d q =
        Eigen::Vector2d(rho[k] * std::cos(phi[k]), rho[k] * std::sin(phi[k])) - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  Eigen::Vector2d nrm = eig.eigenvectors().col(0);  // smallest eigenvalue: the normal
  double d = nrm.dot(mean);
  if (d < 0.0) {
    nrm = -nrm;
    d = -d;
  }
  if (d < 0.1) return false;
  double alpha = std::atan2(nrm.y(), nrm.x());
  // Readings close enough to the normal (grazing ones carry the angle's error into range).
  std::vector<std::size_t> keep;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < phi.size(); ++k) {
    const double inc = wrapAngle(phi[k] - alpha);
    if (std::abs(inc) > options_.max_incidence) continue;
    keep.push_back(k);
    lo = std::min(lo, phi[k]);
    hi = std::max(hi, phi[k]);
  }
  if (static_cast<int>(keep.size()) < options_.min_points || hi - lo < options_.min_span)
    return false;
  // Gauss-Newton on rho = d / cos(phi - alpha) + b.
  double b = 0.0;
  Eigen::Matrix3d h;
  double sse = 0.0;
  for (int iter = 0; iter < 8; ++iter) {
    h.setZero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    sse = 0.0;
    for (std::size_t k : keep) {
      const double c = std::cos(phi[k] - alpha);
      if (c < 0.05) return false;
      const double sec = 1.0 / c;
      const double e = rho[k] - d * sec - b;
      const Eigen::Vector3d j(sec, -d * sec * std::tan(phi[k] - alpha), 1.0);  // d(model)/d(d, alpha, b)
      h += j * j.transpose();
      g += j * e;
      sse += e * e;
    }
    const Eigen::Vector3d delta = h.ldlt().solve(g);
    if (!delta.allFinite()) return false;
    d += delta(0);
    alpha += delta(1);
    b += delta(2);
    if (delta.cwiseAbs().maxCoeff() < 1e-7) break;
  }
  const double dof = static_cast<double>(keep.size()) - 3.0;
  const double sigma2 = std::max(sse / dof, 1e-8);
  const Eigen::Matrix3d covariance = h.inverse() * sigma2;
  const double var_b = covariance(2, 2);
  if (!std::isfinite(var_b) || var_b <= 0.0 || !std::isfinite(b)) return false;
  fit->rms = std::sqrt(sse / static_cast<double>(keep.size()));
  if (fit->rms > options_.max_rms) return false;
  if (std::abs(b) > options_.limit) {
    ++rejected_;
    return false;
  }
  fit->b = b;
  fit->information = 1.0 / var_b;
  return true;
}

}  // namespace lidarmap::filter
