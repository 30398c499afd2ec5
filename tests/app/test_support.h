#pragma once

// Helpers shared by the GUI tests (header-only: each test is its own program).

#include <QDir>
#include <QString>
#include <QWidget>
#include <cmath>
#include <cstdlib>

#include "scan/laser_scan.h"

namespace lidarmap::testing {

// Where screenshots go: $LIDARMAP_SCREENSHOT_DIR, else the build's tests/app/screenshots.
inline QString screenshotPath(const QString& file_name) {
  const char* env = std::getenv("LIDARMAP_SCREENSHOT_DIR");
  const QString dir =
      env && *env ? QString::fromLocal8Bit(env) : QStringLiteral(LIDARMAP_SCREENSHOT_DIR);
  QDir().mkpath(dir);
  return QDir(dir).filePath(file_name);
}

// Grabs `w` into screenshotPath(file_name) as PNG and says where; false when it was not saved.
inline bool saveScreenshot(QWidget& w, const QString& file_name) {
  const QString shot = screenshotPath(file_name);
  if (!w.grab().save(shot, "PNG")) {
    qWarning("could not save the screenshot %s", qPrintable(shot));
    return false;
  }
  qInfo("screenshot: %s", qPrintable(shot));
  return true;
}

// An LMS100-shaped scan (541 beams, 0.5 deg, -135..+135 deg) of a circle of `radius` m around
// the sensor; `gap_from..gap_to` (beam indices) read 0 (no return).
inline LaserScan circleScan(float radius, std::size_t gap_from = 0, std::size_t gap_to = 0) {
  LaserScan s;
  s.angle_min = static_cast<float>(-135.0 * M_PI / 180.0);
  s.angle_increment = static_cast<float>(0.5 * M_PI / 180.0);
  s.scan_time = 0.02f;
  s.ranges.assign(541, radius);
  for (std::size_t i = gap_from; i < gap_to && i < s.ranges.size(); ++i) s.ranges[i] = 0.0f;
  return s;
}

}  // namespace lidarmap::testing
