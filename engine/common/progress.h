#pragma once

#include <functional>
#include <string>

#include "common/result.h"

namespace lidarmap {

// Long work (writing a big file, reading a recording) reports the fraction done, 0..1, through
// one of these and stops when it returns false. Called on the working thread; empty = no reports.
using ProgressCallback = std::function<bool(double fraction)>;

// The error text of work stopped by its progress callback (see cancelled()).
inline constexpr const char* kCancelledError = "cancelled";

inline Status cancelledStatus() { return Status::failure(kCancelledError); }
inline bool cancelled(const Status& s) { return !s && s.error() == kCancelledError; }

// Reports `progress` for the part [from, to] of a longer job: the part's fraction f is passed on
// as from + f * (to - from). Empty when `progress` is.
inline ProgressCallback progressPart(const ProgressCallback& progress, double from, double to) {
  if (!progress) return {};
  return [progress, from, to](double f) { return progress(from + f * (to - from)); };
}

// Calls `progress` (when set) with `fraction`; false when it asked to stop.
inline bool keepGoing(const ProgressCallback& progress, double fraction) {
  return !progress || progress(fraction);
}

}  // namespace lidarmap
