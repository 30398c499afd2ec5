#pragma once

#include <vector>

#include "common/result.h"
#include "detect/detected_object.h"
#include "detect/scan_segment.h"
#include "detect/scan_segmenter.h"
#include "scan/laser_scan.h"

namespace lidarmap::detect {

struct ObjectDetectorOptions {
  ScanSegmenterOptions segmenter;

  // m; the radius assumed for segments of one or two points, whose own extent says nothing
  // about the object's size: the lab's 40 mm table legs.
  double assumed_radius = 0.020;
  // m; compact segments (estimated diameter up to this) that are neither lines nor a sane circle
  // are round objects; larger ones are unknown.
  double max_round_diameter = 0.30;

  // A segment is a line when it has line_min_points, spans line_min_length and its total least
  // squares residual is at most line_max_rms (2.5 σ of the LMS100's range noise).
  int line_min_points = 5;
  double line_min_length = 0.20;  // m
  double line_max_rms = 0.030;    // m

  // A circle fit (Taubin) of a segment with circle_min_points is sane when its radius lies in
  // [circle_min_radius, circle_max_radius], its RMS residual is at most circle_max_rms, its
  // centre lies beyond the points as seen from the scanner (the scanner sees the convex side),
  // and its diameter is consistent with the visible width: at least the extent less the range
  // noise and at most the extent plus two beam spacings (a wider object would have been hit by
  // the beams on either side). With 12 mm range noise a 40 mm leg rarely passes up close only.
  int circle_min_points = 4;
  double circle_min_radius = 0.005;  // m
  double circle_max_radius = 0.50;   // m
  double circle_max_rms = 0.020;     // m
};

// Turns a scan into objects: segments it (ScanSegmenter), then describes each segment.
//
// For every segment: extent = distance between its end points; a line fit (>= 2 points) and a
// Taubin circle fit (>= 3 points). Then, in this order:
//  1. a line when the line test of the options passes: centre = the middle between the end
//     points' projections onto the fitted line, diameter = the line's length;
//  2. round, when the circle fit is sane: centre and diameter (2·radius) from the fit;
//  3. round, when the estimated diameter is at most max_round_diameter: the centre is the
//     mean point pushed away from the scanner, along the ray through it, by π/4 of a radius
//     (assumed_radius for one or two points, else half the estimated diameter). π/4·R is the
//     mean depth of a circle's centre behind its visible surface when the beams fall uniformly
//     across it, so the push-back is unbiased for a round object;
//  4. otherwise unknown, centre = the mean point.
// The estimated diameter (cases 3 and 4) is the extent plus one beam spacing at the segment's
// range (range·Δφ): the true width lies between the extent and the extent plus two spacings
// (the neighbouring beams missed it), and one spacing is the mean for a random beam phase. A
// single-point segment at 4.3 m and 0.5° gets 37.5 mm: minDetectableSizeAtRange.
class ObjectDetector {
 public:
  // Throws std::invalid_argument with validate()'s message on bad options.
  explicit ObjectDetector(const ObjectDetectorOptions& options = {});

  // Checks the options, the segmenter's included; messages name the key.
  static Status validate(const ObjectDetectorOptions& options);

  // The scan's objects, in beam order, in the scan's frame.
  std::vector<DetectedObject> detect(const LaserScan& scan) const;
  // One segment's description (the steps above); the segment's points are in the scan's frame.
  DetectedObject describe(const ScanSegment& segment) const;

  const ObjectDetectorOptions& options() const { return options_; }
  const ScanSegmenter& segmenter() const { return segmenter_; }

 private:
  bool circleIsSane(const CircleFit& fit, const Eigen::Vector2d& mean, double extent,
                    double spacing) const;

  const ObjectDetectorOptions options_;
  const ScanSegmenter segmenter_;
};

}  // namespace lidarmap::detect
