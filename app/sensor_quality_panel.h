#pragma once

#include <QWidget>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "filter/mean_filter.h"
#include "filter/wall_rmse.h"
#include "scan/laser_scan.h"
#include "session/snapshot.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;
class QTimer;

namespace QtCharts {
class QChartView;
class QLineSeries;
class QScatterSeries;
class QValueAxis;
}  // namespace QtCharts

namespace lidarmap::app {

// The Sensor quality dock: the wall RMSE check of the LMS100's statistical error (the classic
// test of thesis-lidar-mapping-2016, section 4; engine/filter/wall_rmse). The scanner faces a
// flat wall at a known perpendicular distance; for the beams of a sector (device angles, 90 deg
// straight ahead) each point's coordinate perpendicular to the wall is compared with that
// distance, one RMSE per scan.
//
// It shows the RMSE of every scan as a chart over time, raw and after the software mean filter
// over N scans (filter::MeanFilter; "every N" = one averaged scan per N inputs, as the device's
// filter and `lidarmap-cli rmse --mean N` do, or a sliding mean, one per input), their running
// statistics, and a live before/after plot of the current scan's sector: each beam's error
// against the known distance, raw and with the sliding mean over the last N scans.
//
// Every scan counts, not just one per snapshot: the window gets at most 30 snapshots a second,
// so it reads the scans each snapshot carries (Snapshot::recent_scans, the last 128) and takes
// those it has not seen. Only when more than 128 scans pass between two snapshots it sees (a
// replay at "max" speed) are some missed; they are counted and shown as skipped. Changing the
// sector, the distance or N starts the series afresh; so does a new source.
class SensorQualityPanel : public QWidget {
  Q_OBJECT

 public:
  // One point of a series: the scan's 1-based number in its session, its time (s, from the
  // first scan of the series), its RMSE (m) and the sector beams that returned.
  struct Point {
    uint64_t scan_index = 0;
    double t = 0.0;
    double rmse = 0.0;
    int beams = 0;
  };
  // Running statistics of a series (m); like filter::WallRmseSummary.
  struct Stats {
    std::size_t scans = 0;
    double mean = 0.0, min = 0.0, max = 0.0, std = 0.0;
  };
  static constexpr double kChartSeconds = 60.0;  // the RMSE chart shows the last minute

  explicit SensorQualityPanel(QWidget* parent = nullptr);
  ~SensorQualityPanel() override;

  // The controls (each change starts the series afresh). Degrees are device angles.
  void setSector(double start_deg, double end_deg);
  void setKnownDistance(double metres);
  void setMeanScans(int n);  // 1 = no filter; 2..100
  void setSlidingMean(bool sliding);
  filter::WallRmseOptions options() const;
  int meanScans() const;
  bool slidingMean() const;

  // Takes the snapshot's scans that this panel has not seen yet (see the class comment).
  void showSnapshot(const session::Snapshot& snapshot);
  // Forgets the series; the next scan starts a new one.
  void reset();

  const std::vector<Point>& rawSeries() const { return raw_; }
  const std::vector<Point>& meanSeries() const { return mean_; }
  Stats rawStats() const { return stats(raw_); }
  Stats meanStats() const { return stats(mean_); }
  uint64_t skippedScans() const { return skipped_; }
  // The texts the user sees: the statistics, and the current scan's figures.
  QString summaryText() const;
  QString currentText() const;
  QtCharts::QChartView* rmseChart() const { return rmse_view_; }
  QtCharts::QChartView* profileChart() const { return profile_view_; }

 protected:
  void showEvent(QShowEvent* event) override;  // the charts catch up with what came while hidden

 private:
  void optionsEdited();
  void addScan(const LaserScan& scan, uint64_t index);
  void scheduleRedraw();
  void redraw();
  void redrawProfile();
  void updateTexts();
  static Stats stats(const std::vector<Point>& series);

  QDoubleSpinBox* start_spin_ = nullptr;
  QDoubleSpinBox* end_spin_ = nullptr;
  QDoubleSpinBox* known_spin_ = nullptr;
  QSpinBox* mean_spin_ = nullptr;
  QComboBox* mode_box_ = nullptr;
  QLabel* summary_label_ = nullptr;
  QLabel* current_label_ = nullptr;
  QLabel* note_label_ = nullptr;
  QtCharts::QChartView* rmse_view_ = nullptr;
  QtCharts::QLineSeries* raw_line_ = nullptr;
  QtCharts::QLineSeries* mean_line_ = nullptr;
  QtCharts::QValueAxis* rmse_x_ = nullptr;
  QtCharts::QValueAxis* rmse_y_ = nullptr;
  QtCharts::QChartView* profile_view_ = nullptr;
  QtCharts::QScatterSeries* profile_raw_ = nullptr;
  QtCharts::QLineSeries* profile_mean_ = nullptr;
  QtCharts::QLineSeries* profile_zero_ = nullptr;
  QtCharts::QValueAxis* profile_x_ = nullptr;
  QtCharts::QValueAxis* profile_y_ = nullptr;
  QTimer* redraw_timer_ = nullptr;

  filter::WallRmseOptions options_;
  std::unique_ptr<filter::MeanFilter> series_filter_;  // the mean series (N >= 2)
  std::unique_ptr<filter::MeanFilter> live_filter_;    // sliding, for the before/after plot
  std::vector<Point> raw_;
  std::vector<Point> mean_;
  std::optional<double> first_stamp_;
  uint64_t last_index_ = 0;  // the newest scan taken (0: none)
  std::shared_ptr<const LaserScan> last_scan_;
  uint64_t skipped_ = 0;
  int sector_beams_ = 0;
  // The current scan and its live mean, for the before/after plot.
  std::shared_ptr<const LaserScan> current_;
  std::optional<LaserScan> current_mean_;
  double current_raw_rmse_ = 0.0, current_mean_rmse_ = 0.0;
};

}  // namespace lidarmap::app
