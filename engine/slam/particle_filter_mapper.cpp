#include "slam/particle_filter_mapper.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "slam/rbpf_resampling.h"

namespace lidarmap::slam {
namespace {

// Scale of the motion prior in the Gauss-Newton match against the scan's sum of squared
// occupancy residuals (up to 1 per beam): 0.1 / sigma^2 (40 per m^2 for a 1-m update's 0.05-m
// sigma) leaves the match to what little structure the scan has along a corridor (an alcove, an
// end wall at 18 m) instead of the wheels' increment: on the simulated loop (66 m legs) the mean
// error over whole runs went from 69 to 58 mm with 0.1 instead of 1 (0.01: 59 mm).
constexpr double kPriorGain = 0.1;
constexpr int kCoarseLevels = 2;
// Where the local odometry's increment since the last update is more than kMotionGate of the
// motion model's sigmas (floored at 1 cm, 0.01 rad) off the odometry's, it is the update's motion
// (see filterUpdate). Without it the filter on the MIT CSAIL log's wheels (5 Hz, turns of up to
// 0.8 rad between scans) tore its map, as it does on the bare wheels.
constexpr double kMotionGate = 2.0;

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

GridUpdateOptions gridOptions(const RbpfOptions& o) {
  GridUpdateOptions g;
  g.update_factor_free = o.update_factor_free;
  g.update_factor_occupied = o.update_factor_occupied;
  g.endpoint_connect_distance = 0.0;
  return g;
}

}  // namespace

std::mt19937_64 ParticleFilterMapper::makeRng(uint64_t seed, uint64_t a, uint64_t b) {
  return std::mt19937_64(
      splitmix64(splitmix64(splitmix64(seed) ^ a) ^ (b * 0x632BE59BD9B4E019ull)));
}

ParticleFilterMapper::ParticleFilterMapper(RbpfOptions options)
    : options_(options), motion_(options_), matcher_(options_) {}

template <typename Fn>
void ParticleFilterMapper::forEachParticle(const Fn& fn) {
  const int n = static_cast<int>(particles_.size());
  const int t = std::min(options_.threads, n);
  if (t <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(t - 1);
  for (int w = 1; w < t; ++w) {
    workers.emplace_back([&, w] {
      for (int i = w; i < n; i += t) fn(i);
    });
  }
  for (int i = 0; i < n; i += t) fn(i);
  for (auto& th : workers) th.join();
}

RbpfProposal ParticleFilterMapper::propose(const TiledGrid& map, const RbpfBeams& beams,
                                           const Pose2D& start, const Pose2D& from,
                                           const Pose2D& delta, double extra_xy,
                                           double extra_theta) const {
  RbpfProposal p;
  // Hector's Gauss-Newton match from the start, with the motion model's prediction as its prior
  // (weighted by kPriorGain / sigma^2 of the increment's noise, sigmas floored so that a
  // standing robot is not pinned): the map decides where it has structure, the odometry where it
  // has none (a corridor's length).
  double sxy, sth;
  motion_.sigmas(delta, sxy, sth, extra_xy, extra_theta);
  sxy = std::max(sxy, 0.02);
  sth = std::max(sth, 0.02);
  // Two coarse levels (0.1 and 0.2 m cells at delta 0.05): with one, the MIT CSAIL loops did not
  // close (the central room's walls doubled); with three, the runs cost ~15% more CPU for
  // about the same accuracy.
  p.matched = matcher_.gaussNewton(map, beams, start, from.compose(delta), kPriorGain / (sxy * sxy),
                                   kPriorGain / (sth * sth), kCoarseLevels);
  if (options_.unobservable_ratio > 0) {
    // Along a direction the scan leaves open (a corridor with nothing ahead in range) the match
    // moves only with the map's cell texture and the sample it started from: keep the motion
    // model's prediction there, as HectorMapper does (its unobservable_ratio). Without this the
    // particles random-walked along the loop's corridors by the motion noise of each update (the
    // 66 m legs came out 0.2-0.45 m long or short; the mean error over the run was 100 mm, 69 mm
    // with it).
    const Pose2D predicted = from.compose(delta);
    double wx, wy;
    if (matcher_.translationalConditioning(map, beams, predicted, &wx, &wy) <
        options_.unobservable_ratio) {
      const double along = (p.matched.x - predicted.x) * wx + (p.matched.y - predicted.y) * wy;
      p.matched.x -= along * wx;
      p.matched.y -= along * wy;
    }
  }
  p.score = matcher_.score(map, beams, p.matched);
  // Sample a grid of poses around the mode (in the map frame's x, y).
  const int nl =
      static_cast<int>(std::floor(options_.llsamplerange / options_.llsamplestep + 1e-9));
  const int na =
      static_cast<int>(std::floor(options_.lasamplerange / options_.lasamplestep + 1e-9));
  std::vector<Eigen::Vector3d> offsets;
  std::vector<double> logs;
  offsets.reserve(static_cast<std::size_t>(2 * nl + 1) * (2 * nl + 1) * (2 * na + 1));
  for (int a = -na; a <= na; ++a) {
    for (int iy = -nl; iy <= nl; ++iy) {
      for (int ix = -nl; ix <= nl; ++ix) {
        const Eigen::Vector3d off(ix * options_.llsamplestep, iy * options_.llsamplestep,
                                  a * options_.lasamplestep);
        const Pose2D x{p.matched.x + off.x(), p.matched.y + off.y(),
                       normalizeAngle(p.matched.theta + off.z())};
        const double l = matcher_.logLikelihood(map, beams, x) +
                         motion_.logDensity(from, delta, x, extra_xy, extra_theta);
        offsets.push_back(off);
        logs.push_back(l);
      }
    }
  }
  const double lmax = *std::max_element(logs.begin(), logs.end());
  double sum = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < logs.size(); ++k) {
    const double w = std::exp(logs[k] - lmax);
    sum += w;
    mean += w * offsets[k];
  }
  mean /= sum;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < logs.size(); ++k) {
    const Eigen::Vector3d d = offsets[k] - mean;
    cov += std::exp(logs[k] - lmax) / sum * d * d.transpose();
  }
  // The Gaussian is centred on the match itself: the samples' weighted mean follows the kernel
  // likelihood's piecewise (cell-aligned) optimum, which is biased by millimetres against the
  // smooth match, and that bias accumulated along the trajectory (with the particles taking the
  // proposal's mean undrawn, 20-s errors of 30 mm from the samples' mean, 15 mm from the match,
  // on the lab run with slip 0.1).
  p.mean = p.matched;
  p.covariance = cov;
  p.log_normaliser = lmax + std::log(sum);
  return p;
}

Pose2D ParticleFilterMapper::process(const LaserScan& scan, const Pose2D& odometry,
                                     const std::optional<Pose2D>& local_pose) {
  const Pose2D local = local_pose.value_or(odometry);
  const double max_range = options_.maxRange > 0 ? options_.maxRange : scan.range_max - 0.01;
  const double max_urange =
      options_.maxUrange > 0 ? std::min(options_.maxUrange, max_range) : max_range;
  last_was_update_ = false;
  odometry_log_.push_back(odometry);
  local_log_.push_back(local);
  ++stats_.scans;
  if (!started_) {
    // All particles start at the first odometry pose with one map, shared by all.
    started_ = true;
    RbpfParticle first{local, 0.0, 1.0 / options_.particles,
                       TiledGrid(options_.delta, gridOptions(options_)), nullptr};
    first.map.update(scan, local, scan.range_min, max_urange);
    first.node = std::make_shared<const RbpfTrajectoryNode>(
        RbpfTrajectoryNode{local, odometry, local, 0, nullptr});
    particles_.assign(options_.particles, first);
    best_ = 0;
    last_update_odometry_ = odometry;
    last_local_ = local;
    last_update_local_ = local;
    last_update_stamp_ = scan.stamp;
    travelled_ = turned_ = 0.0;
    last_was_update_ = true;
    ++stats_.updates;
    return local;
  }
  // The distance and turn that trigger an update: the local odometry's, which is the better
  // measure where it is given (the MIT CSAIL log's wheels report turns short: counted on them,
  // updates came late, after turns beyond the matcher's basin, and its map tore).
  const Pose2D step = last_local_.inverse().compose(local);
  travelled_ += std::hypot(step.x, step.y);
  turned_ += std::abs(step.theta);
  last_local_ = local;
  const bool due =
      travelled_ >= options_.linearUpdate || turned_ >= options_.angularUpdate ||
      (options_.temporalUpdate >= 0 && scan.stamp - last_update_stamp_ >= options_.temporalUpdate);
  if (due) {
    filterUpdate(scan, odometry, local, max_urange);
  } else {
    // Just motion: every particle follows the (local) odometry from its last update.
    const Pose2D delta = last_update_local_.inverse().compose(local);
    for (auto& p : particles_) p.pose = p.node->pose.compose(delta);
  }
  return particles_[best_].pose;
}

void ParticleFilterMapper::filterUpdate(const LaserScan& scan, const Pose2D& odometry,
                                        const Pose2D& local, double max_urange) {
  Pose2D delta = last_update_odometry_.inverse().compose(odometry);
  const Pose2D local_delta = last_update_local_.inverse().compose(local);
  // Where the local odometry disagrees with the odometry since the last update by more than the
  // motion model allows (kMotionGate sigmas: wheels that slipped or turned badly, as the MIT
  // CSAIL log's do), the local odometry's increment is the motion of this update; within the
  // gate the motion model widens by the disagreement.
  const Pose2D disagreement = delta.inverse().compose(local_delta);
  double extra_xy = std::hypot(disagreement.x, disagreement.y);
  double extra_th = std::abs(normalizeAngle(disagreement.theta));
  {
    double sxy, sth;
    motion_.sigmas(delta, sxy, sth);
    if (extra_xy > kMotionGate * std::max(sxy, 0.01) ||
        extra_th > kMotionGate * std::max(sth, 0.01)) {
      delta = local_delta;
      extra_xy = extra_th = 0.0;
      ++stats_.local_motion;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t update = stats_.updates;
  const uint64_t scan_index = stats_.scans - 1;
  const RbpfBeams beams = matcher_.prepare(scan, max_urange);
  const double min_score = options_.minimumScore * static_cast<double>(beams.size());
  std::vector<uint8_t> failed(particles_.size(), 0);
  // Proposal and weight of every particle.
  forEachParticle([&](int i) {
    RbpfParticle& p = particles_[i];
    std::mt19937_64 rng = makeRng(options_.seed, static_cast<uint64_t>(i), update);
    const Pose2D from = p.node->pose;
    const Pose2D sampled = motion_.sample(from, delta, rng, extra_xy, extra_th);
    if (beams.size() == 0) {
      p.pose = sampled;
      return;
    }
    // Climb from the motion sample or from the odometry prediction, whichever scores better: the
    // sample keeps the particles diverse, the prediction saves a particle whose sample fell
    // outside the matcher's basin (a turn's noise is ~6 degrees with gmapping's stt).
    const Pose2D predicted = from.compose(delta);
    Pose2D start = sampled;
    double best_start = matcher_.score(p.map, beams, sampled);
    if (const double sc = matcher_.score(p.map, beams, predicted); sc > best_start) {
      start = predicted;
      best_start = sc;
    }
    // ... or from the local odometry's prediction (laser odometry where it is given), which
    // is the best start where the wheels slipped or turned badly.
    const Pose2D local_predicted = from.compose(local_delta);
    if (const double sc = matcher_.score(p.map, beams, local_predicted); sc > best_start) {
      start = local_predicted;
      best_start = sc;
    }
    const RbpfProposal prop = propose(p.map, beams, start, from, delta, extra_xy, extra_th);
    if (prop.score < min_score) {
      failed[i] = 1;
      p.pose = sampled;
      p.log_weight += (matcher_.logLikelihood(p.map, beams, sampled) +
                       motion_.logDensity(from, delta, sampled, extra_xy, extra_th)) /
                      options_.ogain;
      return;
    }
    // Draw from N(mean, covariance); a tiny floor keeps the Cholesky factor defined. (Taking the
    // mode itself, as gmapping's code does, was ~3 mm more accurate at 20 s on the simulated
    // runs, but Gauss-Newton converges to the same mode from every start on one map, so the
    // particles that share an ancestor would never differ and the seed would not matter.)
    Eigen::Matrix3d cov = prop.covariance;
    cov.diagonal() += Eigen::Vector3d(1e-8, 1e-8, 1e-8);
    const Eigen::Matrix3d L = cov.llt().matrixL();
    std::normal_distribution<double> n01(0.0, 1.0);
    Eigen::Vector3d z;
    for (int k = 0; k < 3; ++k) z[k] = n01(rng);
    const Eigen::Vector3d d = L * z;
    p.pose = {prop.mean.x + d.x(), prop.mean.y + d.y(), normalizeAngle(prop.mean.theta + d.z())};
    p.log_weight += prop.log_normaliser / options_.ogain;
  });
  for (uint8_t f : failed) stats_.failed_matches += f;
  // Normalise, pick the best, resample when N_eff is low.
  std::vector<double> lw(particles_.size());
  for (std::size_t i = 0; i < lw.size(); ++i) lw[i] = particles_[i].log_weight;
  const std::vector<double> w = normalizeLogWeights(lw);
  for (std::size_t i = 0; i < w.size(); ++i) particles_[i].weight = w[i];
  best_ = static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
  stats_.neff = effectiveSampleSize(w);
  if (stats_.neff < options_.resampleThreshold * static_cast<double>(particles_.size())) {
    std::mt19937_64 rng = makeRng(options_.seed, 0xFFFFFFFFull, update);
    const double u0 = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const std::vector<int> idx = systematicResample(w, u0, static_cast<int>(particles_.size()));
    std::vector<RbpfParticle> next;
    next.reserve(idx.size());
    int new_best = -1;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      next.push_back(particles_[idx[k]]);  // copies share the map's tiles and the history
      next.back().log_weight = 0.0;
      next.back().weight = 1.0 / static_cast<double>(idx.size());
      if (idx[k] == best_ && new_best < 0) new_best = static_cast<int>(k);
    }
    particles_.swap(next);
    best_ = std::max(new_best, 0);
    ++stats_.resamplings;
  }
  // Map update and history of every particle.
  forEachParticle([&](int i) {
    RbpfParticle& p = particles_[i];
    p.map.update(scan, p.pose, scan.range_min, max_urange);
    p.node = std::make_shared<const RbpfTrajectoryNode>(
        RbpfTrajectoryNode{p.pose, odometry, local, scan_index, p.node});
  });
  last_update_odometry_ = odometry;
  last_update_local_ = local;
  last_update_stamp_ = scan.stamp;
  travelled_ = turned_ = 0.0;
  last_was_update_ = true;
  ++stats_.updates;
  stats_.last_update_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<Pose2D> ParticleFilterMapper::trajectory() const {
  std::vector<Pose2D> out;
  if (particles_.empty()) return out;
  std::vector<const RbpfTrajectoryNode*> nodes;
  for (const RbpfTrajectoryNode* n = particles_[best_].node.get(); n; n = n->parent.get())
    nodes.push_back(n);
  std::reverse(nodes.begin(), nodes.end());
  out.reserve(odometry_log_.size());
  std::size_t k = 0;
  for (std::size_t s = 0; s < odometry_log_.size(); ++s) {
    while (k + 1 < nodes.size() && nodes[k + 1]->scan <= s) ++k;
    const RbpfTrajectoryNode* n = nodes[k];
    Pose2D pose = n->pose.compose(n->local.inverse().compose(local_log_[s]));
    if (k + 1 < nodes.size() && s > n->scan) {
      // Between two updates: the (local) odometry from the earlier one, plus the share of the
      // correction that the later one found (the odometry's increment against the filter's),
      // spread over the scans in between, so that the trajectory has no jump at the update.
      const RbpfTrajectoryNode* m = nodes[k + 1];
      const Pose2D odo_step = n->local.inverse().compose(m->local);
      const Pose2D pf_step = n->pose.inverse().compose(m->pose);
      const Pose2D e = odo_step.inverse().compose(pf_step);
      const double f = static_cast<double>(s - n->scan) / static_cast<double>(m->scan - n->scan);
      pose = pose.compose(Pose2D{f * e.x, f * e.y, f * e.theta});
    }
    out.push_back(pose);
  }
  return out;
}

std::size_t ParticleFilterMapper::memoryBytes() const {
  std::vector<const TiledGrid*> grids;
  grids.reserve(particles_.size());
  for (const auto& p : particles_) grids.push_back(&p.map);
  return TiledGrid::uniqueMemoryBytes(grids);
}

}  // namespace lidarmap::slam
