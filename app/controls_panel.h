#pragma once

#include <QString>
#include <QStringList>
#include <QWidget>
#include <string>
#include <vector>

#include "costmap/layered_costmap.h"
#include "session/mapper_settings.h"
#include "session/mapping_session.h"
#include "session/scan_filter_stage.h"
#include "session/snapshot.h"
#include "slam/mapper_options.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace lidarmap::app {

// The Controls dock's contents: the software filters before the mapper (range gate min/max in m,
// mean filter over N scans, sliding or device-like), the mapping (the mapper, one of those the
// slam::MapperRegistry has, the map resolution 0.02..0.2 m and the main options of the mapper
// chosen: a row per option its description marks as a control, so that a new mapper brings its
// rows with it; each field is named "MAPPER.OPTION", e.g. "rbpf.particles") and
// the robot footprint for the costmap (a circle of robot_radius or a costmap_2d polygon string,
// plus footprint_padding). Filters and footprint apply at once; a mapping change needs a new map,
// so the panel lists what is pending and offers "Restart mapping", which applies all of it at
// once (after session::validate; what it rejects is shown and never sent). It only shows and
// asks: the window forwards its signals to the worker. (Inflation has its own controls in the
// Costmap dock.)
class ControlsPanel : public QWidget {
  Q_OBJECT

 public:
  static constexpr double kMinResolution = 0.02;  // m, HectorOptions' range
  static constexpr double kMaxResolution = 0.2;

  explicit ControlsPanel(QWidget* parent = nullptr);

  // Shows `options` (filters, the mapper and its options in force, the footprint) without
  // emitting.
  void setOptions(const session::SessionOptions& options);
  // The filter counts of the snapshot, and the resolution of its map.
  void showSnapshot(const session::Snapshot& snapshot);

  // What the controls say now.
  session::ScanFilterOptions scanFilter() const;
  double resolution() const;
  // The mapper and the options of every mapper as the controls say now (the options the panel
  // has no field for as in force).
  session::MapperSettings mapperSettings() const;
  // The ones in force (those of the last restart).
  const session::MapperSettings& activeSettings() const { return active_; }
  double activeResolution() const { return active_.resolution(); }
  // Selects the mapper `name` in the mapper box (without restarting; shows its options).
  void setMapper(const std::string& name);
  // The mapper whose option rows are shown (the one chosen in the box).
  std::string shownMapper() const;
  // A restart is needed for what the controls say to take effect.
  bool restartPending() const;
  // "particles 30 → 7"-like entries, one per setting that differs from the one in force.
  QStringList pendingChanges() const;
  // Why the settings shown cannot be applied (session::validate), or empty.
  QString settingsError() const;
  QString noteText() const;
  QString statusText() const;
  QString footprintError() const;

 public slots:
  // What the Restart mapping button does: applies the settings shown, or refuses (false) when
  // they are invalid.
  bool restartMapping();

 signals:
  void scanFilterChanged(const lidarmap::session::ScanFilterOptions& options);
  // Only footprint, robot_radius and footprint_padding are meant.
  void footprintChanged(const lidarmap::costmap::CostmapOptions& footprint);
  // The user asked to restart mapping with these settings (valid; they are now the active ones).
  void restartRequested(const lidarmap::session::MapperSettings& settings);

 private:
  void filterEdited();
  void footprintEdited();
  void updateNote();
  void showMapperOptions();

  QCheckBox* gate_box_ = nullptr;
  QDoubleSpinBox* gate_min_ = nullptr;
  QDoubleSpinBox* gate_max_ = nullptr;
  QCheckBox* mean_box_ = nullptr;
  QSpinBox* mean_n_ = nullptr;
  QComboBox* mean_mode_ = nullptr;
  QCheckBox* offset_auto_ = nullptr;
  QDoubleSpinBox* offset_mm_ = nullptr;
  QLabel* filter_error_ = nullptr;
  QLabel* filter_status_ = nullptr;
  QComboBox* mapper_box_ = nullptr;
  QDoubleSpinBox* resolution_spin_ = nullptr;
  // One field per option a mapper's description marks as a control.
  struct OptionRow {
    slam::OptionSpec spec;
    QWidget* field = nullptr;  // QSpinBox, QDoubleSpinBox, QCheckBox or QComboBox by spec.type
  };
  // A mapper's rows: its labels and fields (shown while it is chosen) and its options.
  struct MapperRows {
    std::string mapper;
    std::vector<QWidget*> widgets;
    std::vector<OptionRow> options;
  };
  std::vector<MapperRows> mapper_rows_;
  static slam::OptionValue fieldValue(const OptionRow& row);
  static void showFieldValue(const OptionRow& row, const slam::OptionValue& value);
  QLabel* settings_error_ = nullptr;
  QLabel* note_ = nullptr;
  QPushButton* restart_button_ = nullptr;
  QComboBox* footprint_kind_ = nullptr;
  QDoubleSpinBox* radius_spin_ = nullptr;
  QLineEdit* polygon_edit_ = nullptr;
  QDoubleSpinBox* padding_spin_ = nullptr;
  QLabel* footprint_error_ = nullptr;
  session::MapperSettings active_;
};

}  // namespace lidarmap::app
