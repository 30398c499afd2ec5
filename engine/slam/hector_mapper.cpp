#include "slam/hector_mapper.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "slam/scan_normals.h"

namespace lidarmap::slam {

HectorMapper::HectorMapper(HectorOptions options) : options_(std::move(options)) {
  GridUpdateOptions g;
  g.update_factor_free = options_.update_factor_free;
  g.update_factor_occupied = options_.update_factor_occupied;
  g.no_return_clear_distance = options_.no_return_clear_distance;
  g.max_cells = options_.max_map_cells;
  g.endpoint_connect_distance = options_.endpoint_connect_distance;
  double res = options_.map_resolution;
  for (int l = 0; l < options_.map_multi_res_levels; ++l) {
    levels_.push_back(std::make_unique<OccupancyGrid>(res, 20.0, g));
    res *= 2.0;
  }
}

Pose2D HectorMapper::gaussNewton(const OccupancyGrid& g, const std::vector<double>& px,
                                 const std::vector<double>& py, Pose2D pose, int iterations,
                                 const Pose2D& prior) const {
  const double inv_res = 1.0 / g.resolution();
  const bool project = project_ && nx_.size() == px.size();
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    for (std::size_t k = 0; k < px.size(); ++k) {
      const double wx = pose.x + c * px[k] - s * py[k];
      const double wy = pose.y + s * px[k] + c * py[k];
      double dx, dy;
      const double m = g.interpolate(g.toMapX(wx), g.toMapY(wy), &dx, &dy);
      dx *= inv_res;  // per metre
      dy *= inv_res;
      if (project && (nx_[k] != 0.0 || ny_[k] != 0.0)) {
        const double wnx = c * nx_[k] - s * ny_[k], wny = s * nx_[k] + c * ny_[k];
        const double along = dx * wnx + dy * wny;
        dx = along * wnx;
        dy = along * wny;
      }
      const double r = 1.0 - m;
      const double dtheta = dx * (-s * px[k] - c * py[k]) + dy * (c * px[k] - s * py[k]);
      const Eigen::Vector3d J(dx, dy, dtheta);
      H.noalias() += J * J.transpose();
      b.noalias() += J * r;
    }
    // The motion prior: (xi - prior)^T W (xi - prior) added to the cost.
    const double wl = odometry_prior_ ? options_.odometry_prior_weight_linear : options_.prior_weight_linear;
    const double wa = odometry_prior_ ? options_.odometry_prior_weight_angular : options_.prior_weight_angular;
    H(0, 0) += wl;
    H(1, 1) += wl;
    H(2, 2) += wa;
    b.x() += wl * (prior.x - pose.x);
    b.y() += wl * (prior.y - pose.y);
    b.z() += wa * normalizeAngle(prior.theta - pose.theta);
    if (H.determinant() < 1e-12) break;  // no structure to match against
    const Eigen::Vector3d d = H.ldlt().solve(b);
    if (!d.allFinite()) break;
    pose.x += d.x();
    pose.y += d.y();
    pose.theta = normalizeAngle(pose.theta + d.z());
    if (std::abs(d.x()) < 1e-5 && std::abs(d.y()) < 1e-5 && std::abs(d.z()) < 1e-5) break;
  }
  return pose;
}

void HectorMapper::computeNormals(const std::vector<double>& px, const std::vector<double>& py) {
  estimateScanNormals(px, py, nx_, ny_);
}

double HectorMapper::translationalConditioning(const std::vector<double>& px, const std::vector<double>& py,
                                               const Pose2D& pose, double* weak_x, double* weak_y) const {
  const OccupancyGrid& g = *levels_[0];
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  double a = 0, b = 0, d = 0;  // [[a, b], [b, d]]
  for (std::size_t k = 0; k < px.size(); ++k) {
    double dx, dy;
    g.interpolate(g.toMapX(pose.x + c * px[k] - s * py[k]), g.toMapY(pose.y + s * px[k] + c * py[k]), &dx, &dy);
    double gx = dx, gy = dy;  // points off any surface (legs, corners) constrain every direction
    if (nx_[k] != 0.0 || ny_[k] != 0.0) {
      const double wnx = c * nx_[k] - s * ny_[k], wny = s * nx_[k] + c * ny_[k];
      const double along = dx * wnx + dy * wny;
      gx = along * wnx;
      gy = along * wny;
    }
    a += gx * gx;
    b += gx * gy;
    d += gy * gy;
  }
  const double tr = a + d, det = a * d - b * b;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double lmax = tr / 2 + disc, lmin = tr / 2 - disc;
  if (weak_x && weak_y) {
    // Eigenvector of lmin: (b, lmin - a) or (lmin - d, b).
    double vx = b, vy = lmin - a;
    if (std::hypot(vx, vy) < 1e-12) vx = lmin - d, vy = b;
    if (std::hypot(vx, vy) < 1e-12) vx = a <= d ? 1.0 : 0.0, vy = a <= d ? 0.0 : 1.0;
    const double n = std::hypot(vx, vy);
    *weak_x = vx / n;
    *weak_y = vy / n;
  }
  return lmax > 0 ? std::max(0.0, lmin) / lmax : 0.0;
}

Pose2D HectorMapper::match(const std::vector<double>& px, const std::vector<double>& py, const Pose2D& start,
                           const std::optional<Pose2D>& prior) const {
  Pose2D p = start;
  const Pose2D anchor = prior.value_or(start);
  for (int l = levels() - 1; l >= 0; --l) {
    p = gaussNewton(*levels_[l], px, py, p, l == 0 ? options_.iterations_fine : options_.iterations_coarse, anchor);
  }
  return p;
}

double HectorMapper::score(const std::vector<double>& px, const std::vector<double>& py, const Pose2D& pose,
                           int level) const {
  if (px.empty()) return 0.0;
  const OccupancyGrid& g = *levels_[level];
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  double sum = 0;
  for (std::size_t k = 0; k < px.size(); ++k) {
    sum += g.interpolate(g.toMapX(pose.x + c * px[k] - s * py[k]), g.toMapY(pose.y + s * px[k] + c * py[k]));
  }
  return sum / static_cast<double>(px.size());
}

Pose2D HectorMapper::correlativeSearch(const std::vector<double>& px, const std::vector<double>& py,
                                       const Pose2D& prior) const {
  // On the second-finest level (or the only one): fine enough to separate basins, coarse enough
  // to be smooth. Points are thinned to at most ~180.
  const int level = std::min(1, levels() - 1);
  const OccupancyGrid& g = *levels_[level];
  const std::size_t stride = std::max<std::size_t>(1, px.size() / 180);
  std::vector<double> sx, sy;
  double far = 1.0;
  for (std::size_t k = 0; k < px.size(); k += stride) {
    sx.push_back(px[k]);
    sy.push_back(py[k]);
    far = std::max(far, std::hypot(px[k], py[k]));
  }
  const double step_lin = g.resolution() * 0.5;
  const double step_ang = std::clamp(g.resolution() / std::min(far, 15.0), 0.005, 0.03);
  const int nl = static_cast<int>(std::ceil(options_.recovery_search_linear / step_lin));
  const int na = static_cast<int>(std::ceil(options_.recovery_search_angular / step_ang));
  double best = -1;
  Pose2D best_pose = prior;
  std::vector<double> rx(sx.size()), ry(sx.size());
  for (int a = -na; a <= na; ++a) {
    const double th = prior.theta + a * step_ang;
    const double c = std::cos(th), s = std::sin(th);
    for (std::size_t k = 0; k < sx.size(); ++k) {
      rx[k] = g.toMapX(prior.x + c * sx[k] - s * sy[k]);
      ry[k] = g.toMapY(prior.y + s * sx[k] + c * sy[k]);
    }
    for (int ix = -nl; ix <= nl; ++ix) {
      for (int iy = -nl; iy <= nl; ++iy) {
        const double ox = ix * step_lin / g.resolution(), oy = iy * step_lin / g.resolution();
        double sum = 0;
        for (std::size_t k = 0; k < rx.size(); ++k) sum += g.interpolate(rx[k] + ox, ry[k] + oy);
        // Prefer the smaller correction among equals (deterministic tie-break by loop order).
        if (sum > best + 1e-9) {
          best = sum;
          best_pose = Pose2D{prior.x + ix * step_lin, prior.y + iy * step_lin, normalizeAngle(th)};
        }
      }
    }
  }
  return best_pose;
}

Pose2D HectorMapper::process(const LaserScan& scan, const std::optional<Pose2D>& odometry) {
  ++stats_.scans;
  std::vector<double> px, py;
  px.reserve(scan.size());
  py.reserve(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.valid(i)) continue;
    const double r = scan.ranges[i];
    if (r < options_.laser_min_dist || r > options_.laser_max_dist) continue;
    const double a = scan.angle(i);
    px.push_back(r * std::cos(a));
    py.push_back(r * std::sin(a));
  }

  computeNormals(px, py);

  // The prior.
  Pose2D prior = pose_;
  odometry_prior_ = false;
  if (options_.use_odometry && odometry && last_odometry_) {
    prior = pose_.compose(last_odometry_->inverse().compose(*odometry));
    odometry_prior_ = true;
  } else if (options_.constant_velocity_prior && stats_.scans > 2) {
    Pose2D delta = previous_pose_.inverse().compose(pose_);
    // Scale the last motion to this scan's interval and clamp it to a plausible speed.
    const double dt_prev = stamp_ - previous_stamp_, dt = scan.stamp - stamp_;
    const double period = scan.scan_time > 0 ? scan.scan_time : 0.02;
    const double k = dt_prev > 1e-6 && dt > 1e-6 ? std::clamp(dt / dt_prev, 0.0, 4.0) : 1.0;
    delta.x *= k, delta.y *= k, delta.theta *= k;
    const double interval = dt > 1e-6 ? dt : period;
    const double lin = std::hypot(delta.x, delta.y) / interval, ang = std::abs(delta.theta) / interval;
    if (lin > options_.max_velocity_linear) {
      const double f = options_.max_velocity_linear / lin;
      delta.x *= f, delta.y *= f;
    }
    if (ang > options_.max_velocity_angular) delta.theta *= options_.max_velocity_angular / ang;
    prior = pose_.compose(delta);
  }
  if (odometry) last_odometry_ = odometry;

  Pose2D estimate = prior;
  if (have_map_ && px.size() >= 10) {
    project_ = false;
    estimate = match(px, py, prior);
    double wx = 0, wy = 0;
    // Judged at the prior: a plain match may already have slid along the weak direction to where
    // some structure is (the corner the robot just left), where it would look well conditioned.
    const double cond = options_.normal_projection ? translationalConditioning(px, py, prior, &wx, &wy) : 1.0;
    if (cond < options_.degeneracy_ratio) {
      // Featureless along one direction: let the motion prior, not the map's texture, decide it.
      project_ = true;
      estimate = match(px, py, prior);
      project_ = false;
      ++stats_.degenerate;
      if (cond < options_.unobservable_ratio) {
        const double along = (estimate.x - prior.x) * wx + (estimate.y - prior.y) * wy;
        estimate.x -= along * wx;
        estimate.y -= along * wy;
        ++stats_.unobservable;
      }
    }
    double s = score(px, py, estimate);
    if (options_.recovery_enabled) {
      const double jump = std::hypot(estimate.x - prior.x, estimate.y - prior.y);
      const double turn = std::abs(normalizeAngle(estimate.theta - prior.theta));
      const bool implausible = jump > options_.max_jump_linear || turn > options_.max_jump_angular;
      const bool low = typical_score_ > 0 && s < options_.recovery_score_ratio * typical_score_;
      if (implausible || low) {
        ++stats_.poor_matches;
        const Pose2D coarse = correlativeSearch(px, py, prior);
        const Pose2D refined = match(px, py, coarse, coarse);
        const double rs = score(px, py, refined);
        // The recovered pose must lie within the searched window (plus a little refinement).
        const bool refined_ok =
            std::hypot(refined.x - prior.x, refined.y - prior.y) <= options_.recovery_search_linear + 0.2 &&
            std::abs(normalizeAngle(refined.theta - prior.theta)) <= options_.recovery_search_angular + 0.1;
        if (refined_ok && rs > s) {
          ++stats_.recoveries;
          estimate = refined;
          s = rs;
        } else if (implausible) {
          estimate = prior;  // neither is credible: trust the motion model for this scan
          s = score(px, py, prior);
        }
      }
    }
    stats_.last_score = s;
    // Running typical score of good matches (slow, so that one bad scan does not lower it).
    if (typical_score_ == 0) {
      typical_score_ = s;
    } else if (s >= options_.recovery_score_ratio * typical_score_) {
      typical_score_ = 0.95 * typical_score_ + 0.05 * s;
    }
  }
  previous_pose_ = pose_;
  pose_ = estimate;
  previous_stamp_ = stamp_;
  stamp_ = scan.stamp;

  // Map update after enough motion (always for the first scan).
  const double moved = std::hypot(pose_.x - last_update_pose_.x, pose_.y - last_update_pose_.y);
  const double turned = std::abs(normalizeAngle(pose_.theta - last_update_pose_.theta));
  if (!have_map_ || moved >= options_.map_update_distance_thresh || turned >= options_.map_update_angle_thresh) {
    for (auto& g : levels_) g->update(scan, pose_, options_.laser_min_dist, options_.laser_max_dist);
    last_update_pose_ = pose_;
    have_map_ = true;
    ++stats_.map_updates;
  }
  return pose_;
}

}  // namespace lidarmap::slam
