#pragma once

#include <QString>
#include <QWidget>
#include <array>
#include <memory>

#include "session/compare_run.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;

namespace QtCharts {
class QChartView;
class QLineSeries;
class QValueAxis;
}  // namespace QtCharts

namespace lidarmap::widgets {
class MapView;
}

namespace lidarmap::app {

// Tools > Compare Mappers: maps one recording with two configurations (a mapper and its options
// each) side by side, on two threads of a session::CompareRun, then shows both final maps with
// their trajectories, the trajectories' difference over time (both aligned at their first pose),
// a table of each one's Kuemmerle relation error of each kind (consecutive, random, revisit, all)
// when the recording has ground truth (simulator recordings), and a table of figures: scans per
// second, map size, ...
//
// A top-level window of its own (parented to the main window, so it closes with it). The
// mapping never runs on the GUI thread: progress is polled, the result arrives queued.
class CompareWindow : public QWidget {
  Q_OBJECT

 public:
  explicit CompareWindow(QWidget* parent = nullptr);
  ~CompareWindow() override;  // cancels a run and waits for its threads

  void setRecordingPath(const QString& path);
  QString recordingPath() const;
  // Configuration of side 0 (A) or 1 (B): mapper, options file (empty: defaults), map resolution
  // and use_odometry; the values an options file gives replace the last two.
  void setConfiguration(int side, session::ComparedMapper kind, const QString& options_path = {},
                        double resolution = 0.05, bool use_odometry = false);
  session::ComparedMapper mapperKind(int side) const;
  // The relations the next run scores against (defaults: slam::RelationOptions').
  void setRelationOptions(const slam::RelationOptions& options) { relation_options_ = options; }
  const slam::RelationOptions& relationOptions() const { return relation_options_; }

  bool running() const { return static_cast<bool>(run_) && !finished_; }
  // The last finished comparison (null before one or after a failure).
  const session::CompareResult* result() const { return result_.get(); }
  // The last error shown (empty when none).
  QString errorText() const { return error_text_; }
  QString statusText() const;

  widgets::MapView* mapView(int side) const { return views_[static_cast<std::size_t>(side)]; }
  QtCharts::QChartView* differenceChart() const { return chart_view_; }
  QtCharts::QLineSeries* translationSeries() const { return translation_series_; }
  QtCharts::QLineSeries* rotationSeries() const { return rotation_series_; }
  // Side's translational error per consecutive relation (mm against the time of the relation's
  // end).
  QtCharts::QChartView* errorChart() const { return error_chart_view_; }
  QtCharts::QLineSeries* errorSeries(int side) const {
    return error_series_[static_cast<std::size_t>(side)];
  }
  // The relation errors: rows consecutive A, consecutive B, random A, ..., all A, all B
  // (relationRow: kind_index a RelationKind's value, kRelationKindCount for all); columns kind,
  // run, mean and max translational error (mm), mean rotational error (deg), relations matched of
  // those given.
  QTableWidget* relationTable() const { return relation_table_; }
  static int relationRow(int kind_index, int side) { return kind_index * 2 + side; }
  QTableWidget* figuresTable() const { return table_; }
  QProgressBar* progressBar(int side) const { return bars_[static_cast<std::size_t>(side)]; }

 public slots:
  // Starts a comparison with what the window shows; false (and the reason in the window) when
  // an options file cannot be loaded or a run is going.
  bool run();
  void cancel();
  // Writes the last comparison into `directory` (session::saveCompareResult: both trajectories,
  // the relations for slam_score.py, the difference); false with the reason shown on failure.
  bool saveResultsTo(const QString& directory);

 signals:
  // A run ended: ok with a result (also when cancelled), or failed with errorText().
  void finished(bool ok);

 private:
  struct Side {
    QComboBox* mapper = nullptr;
    QLineEdit* options = nullptr;
    QDoubleSpinBox* resolution = nullptr;
    QSpinBox* particles = nullptr;
    QCheckBox* use_odometry = nullptr;  // hector_mapping's use_odometry (Hector, laser odometry)
    QLabel* caption = nullptr;
  };

  QWidget* createSide(int side);
  void browseRecording();
  void saveResultsDialog();
  void browseOptions(int side);
  // Loads side's options file into the spin boxes (so they show what is in force).
  void optionsFileChosen(int side);
  void mapperChanged(int side);
  Result<session::MapperConfig> configuration(int side) const;
  void pollProgress();
  void onRunFinished();
  void showResult(const session::CompareResult& r);
  void fillRelationTable(const session::CompareResult& r);
  void fillTable(const session::CompareResult& r);
  void showError(const QString& text);
  void setRunning(bool on);

  QLineEdit* recording_ = nullptr;
  std::array<Side, 2> sides_;
  QPushButton* run_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QPushButton* save_button_ = nullptr;
  std::array<QProgressBar*, 2> bars_{};
  QLabel* status_ = nullptr;
  std::array<widgets::MapView*, 2> views_{};
  QtCharts::QChartView* chart_view_ = nullptr;
  QtCharts::QLineSeries* translation_series_ = nullptr;
  QtCharts::QLineSeries* rotation_series_ = nullptr;
  QtCharts::QValueAxis* time_axis_ = nullptr;
  QtCharts::QValueAxis* translation_axis_ = nullptr;
  QtCharts::QValueAxis* rotation_axis_ = nullptr;
  QtCharts::QChartView* error_chart_view_ = nullptr;
  std::array<QtCharts::QLineSeries*, 2> error_series_{};
  QtCharts::QValueAxis* error_time_axis_ = nullptr;
  QtCharts::QValueAxis* error_axis_ = nullptr;
  QLabel* difference_label_ = nullptr;
  QTableWidget* relation_table_ = nullptr;
  QTableWidget* table_ = nullptr;
  QTimer* poll_ = nullptr;
  slam::RelationOptions relation_options_;

  std::unique_ptr<session::CompareRun> run_;
  bool finished_ = true;
  std::unique_ptr<session::CompareResult> result_;
  QString error_text_;
};

}  // namespace lidarmap::app
