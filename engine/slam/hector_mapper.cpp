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
      if (project && sparse_[k]) continue;  // texture, not structure (see computeNormals)
      if (project) projectOnNormal(nx_[k], ny_[k], c, s, dx, dy);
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
  estimateScanNormals(px, py, nx_, ny_, &sparse_);
}

double HectorMapper::translationalConditioning(const std::vector<double>& px, const std::vector<double>& py,
                                               const Pose2D& pose, double* weak_x, double* weak_y) const {
  const OccupancyGrid& g = *levels_[0];
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  double a = 0, b = 0, d = 0;  // [[a, b], [b, d]]
  for (std::size_t k = 0; k < px.size(); ++k) {
    double dx, dy;
    g.interpolate(g.toMapX(pose.x + c * px[k] - s * py[k]), g.toMapY(pose.y + s * px[k] + c * py[k]), &dx, &dy);
    // Sparse points on no fitted surface (far along a wall seen at a grazing angle) are left out:
    // their full gradient is the cell texture along the wall. Dense ones (corners, legs, short
    // faces such as door jambs) constrain every direction.
    if (sparse_[k]) continue;
    double gx = dx, gy = dy;
    projectOnNormal(nx_[k], ny_[k], c, s, gx, gy);
    a += gx * gx;
    b += gx * gy;
    d += gy * gy;
  }
  return translationalConditioningOf(a, b, d, weak_x, weak_y);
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

namespace {

// Least-squares slopes (per second) of x, y and the heading over `poses[first..]`, headings
// unwrapped to the newest; `mid_heading` receives the mean heading. False when the stamps span
// no time.
struct Slopes {
  double vx = 0, vy = 0, w = 0, mid_heading = 0;
};
template <typename Poses>
bool fitSlopes(const Poses& poses, std::size_t first, Slopes* out) {
  const auto& last = poses.back();
  const std::size_t n = poses.size() - first;
  if (n < 2) return false;
  double st = 0, sx = 0, sy = 0, sa = 0;
  for (std::size_t i = first; i < poses.size(); ++i) {
    st += poses[i].stamp - last.stamp;
    sx += poses[i].pose.x;
    sy += poses[i].pose.y;
    sa += last.pose.theta + normalizeAngle(poses[i].pose.theta - last.pose.theta);
  }
  st /= n, sx /= n, sy /= n, sa /= n;
  double stt = 0, stx = 0, sty = 0, sta = 0;
  for (std::size_t i = first; i < poses.size(); ++i) {
    const double t = poses[i].stamp - last.stamp - st;
    const double th = last.pose.theta + normalizeAngle(poses[i].pose.theta - last.pose.theta);
    stt += t * t;
    stx += t * (poses[i].pose.x - sx);
    sty += t * (poses[i].pose.y - sy);
    sta += t * (th - sa);
  }
  if (stt < 1e-12) return false;
  *out = {stx / stt, sty / stt, sta / stt, sa};
  return true;
}

}  // namespace

Pose2D HectorMapper::estimatedVelocity() const {
  // Least-squares lines through the window's poses: one scan's match noise moves a slope by ~1/N
  // of what it moves a plain difference, so the constant-velocity prior does not random-walk
  // where the scans constrain nothing (along a featureless corridor). The turn rate, which every
  // scan with walls constrains, comes from a shorter window: robots turn more abruptly than
  // they change speed (the MIT CSAIL log turns by up to 20 deg between scans).
  if (history_.size() < 2) return {};
  const auto& last = history_.back();
  auto firstWithin = [&](double window) {
    std::size_t first = history_.size() - 2;  // always the last two
    while (first > 0 && last.stamp - history_[first - 1].stamp <= window + 1e-9) --first;
    return first;
  };
  Slopes lin, ang;
  if (!fitSlopes(history_, firstWithin(options_.velocity_window), &lin) ||
      !fitSlopes(history_, firstWithin(options_.angular_velocity_window), &ang)) {
    // No usable stamps (all equal): the last inter-scan motion per nominal scan period.
    const Pose2D d = history_[history_.size() - 2].pose.inverse().compose(last.pose);
    return {d.x / 0.02, d.y / 0.02, d.theta / 0.02};
  }
  // The fitted world velocity is that of the window's middle: turn it into the robot frame of
  // that moment, so that composing it onto the newest pose follows an arc.
  const double c = std::cos(lin.mid_heading), s = std::sin(lin.mid_heading);
  return {c * lin.vx + s * lin.vy, -s * lin.vx + c * lin.vy, ang.w};
}

Pose2D HectorMapper::unobservableAnchor(const Pose2D& prior, const Pose2D& estimate,
                                        const std::optional<Pose2D>& odometry_step,
                                        const LaserScan& scan) const {
  if (odometry_step && options_.unobservable_odometry) return pose_.compose(*odometry_step);
  if (!cruise_valid_ || options_.cruise_velocity_window <= 0 || odometry_prior_) return prior;
  const double dt = scan.stamp - stamp_;
  const double interval = dt > 1e-6 ? dt : (scan.scan_time > 0 ? scan.scan_time : 0.02);
  // A robot turning on the spot (the turn rate the walls show is a turn in place's) does not
  // translate; one that drives resumes its cruise velocity.
  const double rate = std::abs(normalizeAngle(estimate.theta - pose_.theta)) / interval;
  if (rate > options_.cruise_turn_rate) return pose_;
  return pose_.compose({cruise_vx_ * interval, cruise_vy_ * interval, 0.0});
}

void HectorMapper::updateCruiseVelocity() {
  // The constrained poses of the current straight stretch within the window, newest first.
  const StampedPose& last = history_.back();
  std::vector<StampedPose> run;
  for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
    if (last.stamp - it->stamp > options_.cruise_velocity_window + 1e-9) break;
    if (std::abs(normalizeAngle(it->pose.theta - last.pose.theta)) > options_.cruise_segment_turn) break;
    if (it->constrained) run.push_back(*it);
  }
  if (run.size() < 2 || run.front().stamp - run.back().stamp < options_.cruise_min_span) return;
  std::reverse(run.begin(), run.end());
  Slopes v;
  if (!fitSlopes(run, 0, &v)) return;
  const double c = std::cos(v.mid_heading), s = std::sin(v.mid_heading);
  cruise_vx_ = c * v.vx + s * v.vy;
  cruise_vy_ = -s * v.vx + c * v.vy;
  cruise_valid_ = true;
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
    const double dt = scan.stamp - stamp_;
    const double interval = dt > 1e-6 ? dt : (scan.scan_time > 0 ? scan.scan_time : 0.02);
    const Pose2D v = estimatedVelocity();  // robot frame: m/s, m/s, rad/s
    Pose2D delta{v.x * interval, v.y * interval, v.theta * interval};
    // Clamp it to a plausible speed.
    const double lin = std::hypot(v.x, v.y), ang = std::abs(v.theta);
    if (lin > options_.max_velocity_linear) {
      const double f = options_.max_velocity_linear / lin;
      delta.x *= f, delta.y *= f;
    }
    if (ang > options_.max_velocity_angular) delta.theta *= options_.max_velocity_angular / ang;
    prior = pose_.compose(delta);
  }
  // The odometry's increment since the last scan, for the directions the scan leaves open.
  std::optional<Pose2D> odometry_step;
  if (odometry && last_odometry_) odometry_step = last_odometry_->inverse().compose(*odometry);
  if (odometry) last_odometry_ = odometry;

  Pose2D estimate = prior;
  bool constrained = true;
  if (have_map_ && px.size() >= 10) {
    // With normal projection the map's gradient at each point counts only along the point's
    // surface normal (and sparse points on no surface not at all), so that the cell texture along
    // a wall exerts no pull along it; where the scan then constrains one direction not at all (a
    // corridor with no end in range), the pose along it is the motion prior's, so that no noise
    // feeds back into the constant-velocity prior ("solution remapping", Zhang et al., ICRA 2016).
    project_ = options_.normal_projection;
    estimate = match(px, py, prior);
    double wx = 0, wy = 0;
    if (project_) {
      // Judged at the prior: the match may already have slid along the weak direction to where
      // some structure is (the corner the robot just left), where it would look well conditioned.
      const double cond = translationalConditioning(px, py, prior, &wx, &wy);
      if (cond < options_.unobservable_ratio) {
        const Pose2D anchor = unobservableAnchor(prior, estimate, odometry_step, scan);
        const double along = (estimate.x - anchor.x) * wx + (estimate.y - anchor.y) * wy;
        estimate.x -= along * wx;
        estimate.y -= along * wy;
        ++stats_.unobservable;
      }
      // Only well-constrained poses measure the cruise velocity: where the scan barely pins a
      // direction (the wall ahead at 15-20 m), the poses along it lag or lead by centimetres, and
      // a velocity fitted to them carries that error through the next unobservable stretch.
      constrained = cond >= options_.cruise_min_conditioning;
    }
    project_ = false;
    double s = score(px, py, estimate);
    if (options_.recovery_enabled) {
      const double jump = std::hypot(estimate.x - prior.x, estimate.y - prior.y);
      const double turn = std::abs(normalizeAngle(estimate.theta - prior.theta));
      const bool implausible = jump > options_.max_jump_linear || turn > options_.max_jump_angular;
      const bool low = typical_score_ > 0 && s < options_.recovery_score_ratio * typical_score_;
      if (implausible || low) {
        ++stats_.poor_matches;
        const Pose2D coarse = correlativeSearch(px, py, prior);
        project_ = options_.normal_projection;
        const Pose2D refined = match(px, py, coarse, coarse);
        project_ = false;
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
  pose_ = estimate;
  stamp_ = scan.stamp;
  history_.push_back({scan.stamp, pose_, constrained});
  if (options_.cruise_velocity_window > 0) updateCruiseVelocity();
  // Keep the poses of the velocity windows, and always the last two.
  const double window = std::max({options_.velocity_window, options_.angular_velocity_window,
                                  options_.cruise_velocity_window});
  while (history_.size() > 2 && history_.back().stamp - history_[1].stamp > window + 1e-9) {
    history_.pop_front();
  }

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
