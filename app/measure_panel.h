#pragma once

#include <QString>
#include <QWidget>
#include <vector>

#include "measure/measurement.h"
#include "measure/measurement_csv.h"
#include "measure_overlay.h"

class QAction;
class QActionGroup;
class QLabel;
class QPushButton;
class QTableWidget;
class QUndoStack;

namespace lidarmap::widgets {
class MapView;
}

namespace lidarmap::app {

// The Measurements dock: the list of measurements made on the map (kind, value, U = 2 sigma,
// points), which it keeps and hands to the map view's MeasureOverlay to draw. Every change (a
// new measurement from the map, a removal, points edited in the table, Clear) is a command on
// its QUndoStack, so Edit ▸ Undo / Redo take it back and forth. Export CSV writes
// measure/measurement_csv.h's format (temporary file + rename).
//
// The uncertainty model follows the map shown (its resolution); the sensor terms are the LMS100
// datasheet's (measure/measurement.h). GUI thread.
class MeasurePanel : public QWidget {
  Q_OBJECT

 public:
  enum Column { kIdColumn = 0, kKindColumn, kValueColumn, kUncertaintyColumn, kPointsColumn };

  explicit MeasurePanel(widgets::MapView* view, QWidget* parent = nullptr);

  QUndoStack* undoStack() const { return undo_; }
  QTableWidget* table() const { return table_; }
  // The tool buttons (Distance, Polyline, Angle: exclusive, checkable; unchecking all leaves the
  // tool) and the Snap to Walls toggle, for a toolbar.
  QList<QAction*> toolActions() const;
  QAction* snapAction() const { return snap_action_; }

  int count() const { return static_cast<int>(items_.size()); }
  const measure::NumberedMeasurement& item(int row) const { return items_[row]; }
  std::vector<measure::NumberedMeasurement> items() const { return items_; }
  measure::UncertaintyModel model() const;
  // The value of row `row` with the current model.
  Result<measure::MeasuredValue> value(int row) const;
  // The last error or confirmation shown under the table.
  QString message() const;

  // Undoable changes (each pushes a command).
  void addMeasurement(const measure::Measurement& m);
  void removeRow(int row);
  // Fails (changing nothing, saying why in `error`) for points the kind cannot take.
  bool setPoints(int row, const std::vector<measure::MapPoint>& points, QString* error = nullptr);
  void clearAll();

  // Writes the CSV (temporary file + rename). False with a message on failure.
  bool exportCsv(const QString& path, QString* error = nullptr);

  // "x y; x y; ..." (m) <-> points; parsePoints fails for anything else.
  static QString formatPoints(const std::vector<measure::MapPoint>& points);
  static bool parsePoints(const QString& text, std::vector<measure::MapPoint>* points);

  // The command implementations call these (the list changes without a new command).
  void insertItem(int row, const measure::NumberedMeasurement& item);
  void eraseItem(int row);
  void replacePoints(int row, const std::vector<measure::MapPoint>& points);
  void replaceAll(const std::vector<measure::NumberedMeasurement>& items);

 public slots:
  void exportCsvDialog();
  void removeSelected();
  // Recomputes the values (e.g. for a map of another resolution) and redraws.
  void refresh();

 signals:
  void changed();
  // Export CSV's answer.
  void exported(const QString& path, bool ok, const QString& message);

 private slots:
  void onCellChanged(int row, int column);
  void onToolChanged(lidarmap::widgets::MeasureTool tool);

 private:
  void showMessage(const QString& text, bool error);
  void pushToView();

  widgets::MapView* view_;
  QUndoStack* undo_;
  QTableWidget* table_;
  QLabel* message_;
  QPushButton* remove_button_;
  QPushButton* export_button_;
  QPushButton* clear_button_;
  QActionGroup* tools_;
  QAction* distance_action_;
  QAction* polyline_action_;
  QAction* angle_action_;
  QAction* snap_action_;
  std::vector<measure::NumberedMeasurement> items_;
  int next_id_ = 1;
  bool filling_ = false;  // the table is being filled: its cellChanged is not an edit
  QString last_dir_;
};

}  // namespace lidarmap::app
