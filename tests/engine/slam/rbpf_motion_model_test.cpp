#include "slam/rbpf_motion_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lidarmap::slam {
namespace {

struct Spread {
  double mx = 0, my = 0, mt = 0, sx = 0, sy = 0, st = 0;
};

Spread sampleSpread(const RbpfMotionModel& m, const Pose2D& delta, int n) {
  std::mt19937_64 rng(42);
  Spread s;
  std::vector<Pose2D> v(n);
  for (auto& p : v) p = m.sampleIncrement(delta, rng);
  for (const auto& p : v)
    s.mx += p.x / n, s.my += p.y / n, s.mt += normalizeAngle(p.theta - delta.theta) / n;
  for (const auto& p : v) {
    s.sx += (p.x - s.mx) * (p.x - s.mx) / (n - 1);
    s.sy += (p.y - s.my) * (p.y - s.my) / (n - 1);
    const double e = normalizeAngle(p.theta - delta.theta) - s.mt;
    s.st += e * e / (n - 1);
  }
  s.sx = std::sqrt(s.sx), s.sy = std::sqrt(s.sy), s.st = std::sqrt(s.st);
  return s;
}

TEST(RbpfMotionModel, SpreadMatchesTheNoiseTerms) {
  RbpfOptions o;
  o.srr = 0.1, o.srt = 0.2, o.str = 0.1, o.stt = 0.2;  // gmapping's defaults
  const RbpfMotionModel m(o);
  const int n = 40000;  // relative std error of a sample std ~ 1/sqrt(2n) = 0.35%
  struct Case {
    Pose2D delta;
    double sxy, sth;
  };
  const Case cases[] = {
      {{1.0, 0.0, 0.0}, 0.1 * 1.0, 0.1 * 1.0},  // straight: srr*t, str*t
      {{0.0, 0.0, 0.5}, 0.2 * 0.5, 0.2 * 0.5},  // turn in place: srt*r, stt*r
      {{0.6, 0.8, -0.3}, 0.1 * 1.0 + 0.2 * 0.3, 0.2 * 0.3 + 0.1 * 1.0},  // both
  };
  for (const auto& c : cases) {
    double sxy, sth;
    m.sigmas(c.delta, sxy, sth);
    EXPECT_NEAR(sxy, c.sxy, 1e-12);
    EXPECT_NEAR(sth, c.sth, 1e-12);
    const Spread s = sampleSpread(m, c.delta, n);
    EXPECT_NEAR(s.mx, c.delta.x, 4 * c.sxy / std::sqrt(n));
    EXPECT_NEAR(s.my, c.delta.y, 4 * c.sxy / std::sqrt(n));
    EXPECT_NEAR(s.mt, 0.0, 4 * c.sth / std::sqrt(n));
    EXPECT_NEAR(s.sx / c.sxy, 1.0, 0.02);
    EXPECT_NEAR(s.sy / c.sxy, 1.0, 0.02);
    EXPECT_NEAR(s.st / c.sth, 1.0, 0.02);
  }
  // Standing still: no noise at all.
  const Spread still = sampleSpread(m, Pose2D{}, 100);
  EXPECT_EQ(still.sx, 0.0);
  EXPECT_EQ(still.st, 0.0);
}

TEST(RbpfMotionModel, SampleAppliesTheIncrementInTheParticlesFrameAndDensityPeaksAtIt) {
  RbpfOptions o;
  o.srr = o.srt = o.str = o.stt = 0.0;
  const RbpfMotionModel exact(o);
  std::mt19937_64 rng(1);
  const Pose2D from{1.0, 2.0, M_PI / 2};
  const Pose2D to = exact.sample(from, Pose2D{1.0, 0.0, 0.1}, rng);
  EXPECT_NEAR(to.x, 1.0, 1e-12);
  EXPECT_NEAR(to.y, 3.0, 1e-12);
  EXPECT_NEAR(to.theta, M_PI / 2 + 0.1, 1e-12);
  RbpfOptions gm;
  gm.srr = 0.1, gm.srt = 0.2, gm.str = 0.1, gm.stt = 0.2;  // gmapping's defaults
  const RbpfMotionModel m{gm};
  const Pose2D delta{1.0, 0.0, 0.0};
  const Pose2D at = from.compose(delta);
  const double peak = m.logDensity(from, delta, at);
  EXPECT_GT(peak, m.logDensity(from, delta, Pose2D{at.x + 0.05, at.y, at.theta}));
  EXPECT_GT(peak, m.logDensity(from, delta, Pose2D{at.x, at.y, at.theta + 0.05}));
  // One sigma (0.1 m) off in x: half a unit less log density.
  EXPECT_NEAR(peak - m.logDensity(from, delta, Pose2D{at.x + 0.1, at.y, at.theta}), 0.5, 1e-9);
  // A known disagreement widens the sigmas in quadrature: 0.1 and 0.1 m make 0.1414 m.
  double sxy, sth;
  m.sigmas(delta, sxy, sth, 0.1, 0.0);
  EXPECT_NEAR(sxy, std::sqrt(0.02), 1e-12);
  EXPECT_NEAR(sth, 0.1, 1e-12);
  EXPECT_NEAR(m.logDensity(from, delta, at, 0.1, 0.0) -
                  m.logDensity(from, delta, Pose2D{at.x + std::sqrt(0.02), at.y, at.theta}, 0.1, 0.0),
              0.5, 1e-9);
}

}  // namespace
}  // namespace lidarmap::slam
