#include "controls_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>
#include <vector>

#include "costmap/footprint.h"

namespace lidarmap::app {

namespace {

constexpr const char* kErrorStyle = "color: #e06c5c;";
constexpr const char* kNoteStyle = "color: #e0a83c;";

QString polygonText(const std::vector<costmap::Point2D>& polygon) {
  QStringList points;
  for (const costmap::Point2D& p : polygon)
    points << QStringLiteral("[%1, %2]").arg(p.x, 0, 'g', 4).arg(p.y, 0, 'g', 4);
  return QStringLiteral("[%1]").arg(points.join(QStringLiteral(", ")));
}

void setTextIfChanged(QLabel* label, const QString& text) {
  if (label->text() != text) label->setText(text);
}

QDoubleSpinBox* metreSpin(QWidget* parent, const char* name, double lo, double hi, double step,
                          int decimals) {
  auto* s = new QDoubleSpinBox(parent);
  s->setObjectName(QString::fromLatin1(name));
  s->setRange(lo, hi);
  s->setSingleStep(step);
  s->setDecimals(decimals);
  s->setSuffix(QObject::tr(" m"));
  s->setKeyboardTracking(false);
  return s;
}

}  // namespace

ControlsPanel::ControlsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(8, 6, 8, 6);

  // Software filters before the mapper.
  auto* filters = new QGroupBox(tr("Filters before the mapper"), this);
  auto* fg = new QGridLayout(filters);
  gate_box_ = new QCheckBox(tr("Range gate"), filters);
  gate_box_->setObjectName(QStringLiteral("rangeGateBox"));
  gate_box_->setToolTip(
      tr("Readings outside the band read as no return for the mapper (the live scan view still "
         "shows every reading). The LMS100's datasheet range is 0.5\u201320 m."));
  gate_min_ = metreSpin(filters, "rangeGateMin", 0.0, 80.0, 0.1, 2);
  gate_max_ = metreSpin(filters, "rangeGateMax", 0.1, 80.0, 0.5, 2);
  fg->addWidget(gate_box_, 0, 0);
  fg->addWidget(new QLabel(tr("min"), filters), 0, 1, Qt::AlignRight);
  fg->addWidget(gate_min_, 0, 2);
  fg->addWidget(new QLabel(tr("max"), filters), 0, 3, Qt::AlignRight);
  fg->addWidget(gate_max_, 0, 4);
  mean_box_ = new QCheckBox(tr("Mean filter"), filters);
  mean_box_->setObjectName(QStringLiteral("meanFilterBox"));
  mean_box_->setToolTip(
      tr("Per-beam mean over N scans, as the LMS100's own filter (which lowers the rate by N) "
         "or sliding (one mean per scan)"));
  mean_n_ = new QSpinBox(filters);
  mean_n_->setObjectName(QStringLiteral("meanFilterScans"));
  mean_n_->setRange(2, 100);
  mean_n_->setPrefix(tr("N = "));
  mean_n_->setKeyboardTracking(false);
  mean_mode_ = new QComboBox(filters);
  mean_mode_->setObjectName(QStringLiteral("meanFilterMode"));
  mean_mode_->addItem(tr("sliding"), static_cast<int>(filter::MeanFilterOptions::kSliding));
  mean_mode_->addItem(tr("one per N"), static_cast<int>(filter::MeanFilterOptions::kDevice));
  fg->addWidget(mean_box_, 1, 0);
  fg->addWidget(mean_n_, 1, 1, 1, 2);
  fg->addWidget(mean_mode_, 1, 3, 1, 2);
  filter_error_ = new QLabel(filters);
  filter_error_->setObjectName(QStringLiteral("filterError"));
  filter_error_->setStyleSheet(QString::fromLatin1(kErrorStyle));
  filter_error_->setWordWrap(true);
  filter_error_->hide();
  fg->addWidget(filter_error_, 2, 0, 1, 5);
  filter_status_ = new QLabel(filters);
  filter_status_->setObjectName(QStringLiteral("filterStatus"));
  filter_status_->setWordWrap(true);
  fg->addWidget(filter_status_, 3, 0, 1, 5);
  layout->addWidget(filters);
  connect(gate_box_, &QCheckBox::toggled, this, [this] { filterEdited(); });
  connect(mean_box_, &QCheckBox::toggled, this, [this] { filterEdited(); });
  for (QDoubleSpinBox* s : {gate_min_, gate_max_})
    connect(s, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this] { filterEdited(); });
  connect(mean_n_, QOverload<int>::of(&QSpinBox::valueChanged), this, [this] { filterEdited(); });
  connect(mean_mode_, QOverload<int>::of(&QComboBox::activated), this, [this] { filterEdited(); });

  // The mapping: the mapper, the resolution and the mapper's main options, all applied by a
  // restart.
  auto* map = new QGroupBox(tr("Mapping"), this);
  map->setObjectName(QStringLiteral("mappingGroup"));
  auto* mg = new QGridLayout(map);
  mg->setColumnStretch(1, 1);
  mapper_box_ = new QComboBox(map);
  mapper_box_->setObjectName(QStringLiteral("controlsMapperBox"));
  mapper_box_->addItem(tr("Hector"), static_cast<int>(session::MapperKind::kHector));
  mapper_box_->addItem(tr("Particle filter"), static_cast<int>(session::MapperKind::kRbpf));
  mapper_box_->setToolTip(
      tr("Hector (scan matching on a multi-resolution map) or the gmapping-style "
         "Rao-Blackwellized particle filter; the toolbar's Mapper box shows the one running"));
  resolution_spin_ = metreSpin(map, "mapResolution", kMinResolution, kMaxResolution, 0.01, 3);
  resolution_spin_->setToolTip(
      tr("map_resolution: the size of the finest map cells (the particle filter's delta too)"));
  mg->addWidget(new QLabel(tr("mapper"), map), 0, 0);
  mg->addWidget(mapper_box_, 0, 1);
  mg->addWidget(new QLabel(tr("map_resolution"), map), 1, 0);
  mg->addWidget(resolution_spin_, 1, 1);

  // Names and ranges as HectorOptions / RbpfOptions and their validate() say. One grid for all
  // rows, so that the fields line up; the rows of the mapper not chosen are hidden.
  int next_row = 2;
  const auto row = [mg, map, &next_row](std::vector<QWidget*>& rows, const QString& name,
                                         QWidget* w, const QString& tip) {
    auto* label = new QLabel(name, map);
    label->setToolTip(tip);
    w->setToolTip(tip);
    mg->addWidget(label, next_row, 0);
    mg->addWidget(w, next_row, 1);
    ++next_row;
    rows.push_back(label);
    rows.push_back(w);
  };
  const auto spin = [map](const char* name, double lo, double hi, double step, int decimals,
                          const QString& suffix) {
    auto* s = new QDoubleSpinBox(map);
    s->setObjectName(QString::fromLatin1(name));
    s->setRange(lo, hi);
    s->setSingleStep(step);
    s->setDecimals(decimals);
    s->setSuffix(suffix);
    s->setKeyboardTracking(false);
    return s;
  };
  levels_spin_ = new QSpinBox(map);
  levels_spin_->setObjectName(QStringLiteral("map_multi_res_levels"));
  levels_spin_->setRange(1, 6);
  levels_spin_->setKeyboardTracking(false);
  row(hector_rows_, QStringLiteral("map_multi_res_levels"), levels_spin_,
      tr("Map levels (1..6), each half the resolution of the one before; matching starts on "
         "the coarsest"));
  distance_thresh_spin_ = spin("map_update_distance_thresh", 0.0, 5.0, 0.05, 2, tr(" m"));
  row(hector_rows_, QStringLiteral("map_update_distance_thresh"), distance_thresh_spin_,
      tr("Distance moved (m, >= 0) before the map is updated again"));
  angle_thresh_spin_ = spin("map_update_angle_thresh", 0.0, 3.14, 0.05, 2, tr(" rad"));
  row(hector_rows_, QStringLiteral("map_update_angle_thresh"), angle_thresh_spin_,
      tr("Angle turned (rad, >= 0) before the map is updated again"));
  factor_free_spin_ = spin("update_factor_free", 0.0, 0.5, 0.05, 2, QString());
  row(hector_rows_, QStringLiteral("update_factor_free"), factor_free_spin_,
      tr("Occupancy probability a free reading adds to a cell, in (0, 0.5)"));
  factor_occupied_spin_ = spin("update_factor_occupied", 0.5, 1.0, 0.05, 2, QString());
  row(hector_rows_, QStringLiteral("update_factor_occupied"), factor_occupied_spin_,
      tr("Occupancy probability a hit adds to a cell, in (0.5, 1)"));
  use_odometry_box_ = new QCheckBox(tr("use_odometry (the recording's, as the prior)"), map);
  use_odometry_box_->setObjectName(QStringLiteral("use_odometry"));
  use_odometry_box_->setToolTip(
      tr("Use a recording's wheel odometry as the motion prior of each match; without it (or "
         "without odometry in the source) the last motion is continued"));
  mg->addWidget(use_odometry_box_, next_row++, 0, 1, 2);
  hector_rows_.push_back(use_odometry_box_);

  particles_spin_ = new QSpinBox(map);
  particles_spin_->setObjectName(QStringLiteral("particles"));
  particles_spin_->setRange(1, 1000);
  particles_spin_->setKeyboardTracking(false);
  row(rbpf_rows_, QStringLiteral("particles"), particles_spin_,
      tr("Number of particles (1..1000), each with its own map: time and memory grow with it"));
  linear_update_spin_ = spin("linearUpdate", 0.0, 10.0, 0.1, 2, tr(" m"));
  row(rbpf_rows_, QStringLiteral("linearUpdate"), linear_update_spin_,
      tr("Distance moved (m, >= 0) before the next filter update (matching, weighting, "
         "resampling, map update); in between the particles follow the odometry"));
  angular_update_spin_ = spin("angularUpdate", 0.0, 3.14, 0.05, 2, tr(" rad"));
  row(rbpf_rows_, QStringLiteral("angularUpdate"), angular_update_spin_,
      tr("Angle turned (rad, >= 0) before the next filter update"));
  resample_spin_ = spin("resampleThreshold", 0.0, 1.0, 0.05, 2, QString());
  row(rbpf_rows_, QStringLiteral("resampleThreshold"), resample_spin_,
      tr("Resample when N_eff = 1 / sum(w\u00b2) falls below this fraction (0..1) of the "
         "particles"));
  auto* odometry = new QLabel(tr("Odometry: laser odometry (scan matching), seeded with the "
                                 "recording's wheel odometry where it has some."),
                              map);
  odometry->setObjectName(QStringLiteral("rbpfOdometryNote"));
  odometry->setWordWrap(true);
  odometry->setStyleSheet(QStringLiteral("color: #9aa5b4;"));
  mg->addWidget(odometry, next_row++, 0, 1, 2);
  rbpf_rows_.push_back(odometry);

  settings_error_ = new QLabel(map);
  settings_error_->setObjectName(QStringLiteral("mapperSettingsError"));
  settings_error_->setStyleSheet(QString::fromLatin1(kErrorStyle));
  settings_error_->setWordWrap(true);
  settings_error_->hide();
  note_ = new QLabel(map);
  note_->setObjectName(QStringLiteral("restartNote"));
  note_->setWordWrap(true);
  note_->setStyleSheet(QString::fromLatin1(kNoteStyle));
  note_->hide();
  restart_button_ = new QPushButton(tr("Restart mapping"), map);
  restart_button_->setObjectName(QStringLiteral("restartMappingButton"));
  restart_button_->setToolTip(tr("Start a new map with these settings; the source goes on"));
  restart_button_->setEnabled(false);
  mg->addWidget(settings_error_, next_row++, 0, 1, 2);
  mg->addWidget(note_, next_row++, 0, 1, 2);
  mg->addWidget(restart_button_, next_row++, 1, Qt::AlignRight);
  layout->addWidget(map);
  connect(mapper_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this] {
    showMapperOptions();
    updateNote();
  });
  for (QDoubleSpinBox* s : {resolution_spin_, distance_thresh_spin_, angle_thresh_spin_,
                            factor_free_spin_, factor_occupied_spin_, linear_update_spin_,
                            angular_update_spin_, resample_spin_})
    connect(s, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this] { updateNote(); });
  for (QSpinBox* s : {levels_spin_, particles_spin_})
    connect(s, QOverload<int>::of(&QSpinBox::valueChanged), this, [this] { updateNote(); });
  connect(use_odometry_box_, &QCheckBox::toggled, this, [this] { updateNote(); });
  connect(restart_button_, &QPushButton::clicked, this, &ControlsPanel::restartMapping);

  // The footprint.
  auto* fp = new QGroupBox(tr("Robot footprint"), this);
  auto* pg = new QGridLayout(fp);
  footprint_kind_ = new QComboBox(fp);
  footprint_kind_->setObjectName(QStringLiteral("footprintKind"));
  footprint_kind_->addItem(tr("Polygon"));
  footprint_kind_->addItem(tr("Circle"));
  radius_spin_ = metreSpin(fp, "robotRadius", 0.01, 3.0, 0.01, 2);
  radius_spin_->setToolTip(tr("robot_radius: the footprint when it is a circle"));
  polygon_edit_ = new QLineEdit(fp);
  polygon_edit_->setObjectName(QStringLiteral("footprintPolygon"));
  polygon_edit_->setToolTip(
      tr("footprint: the outline in the robot frame (x forward, y left, m) as costmap_2d writes "
         "it, e.g. [[0.31, 0.19], [0.31, -0.19], [-0.31, -0.19], [-0.31, 0.19]]"));
  padding_spin_ = metreSpin(fp, "footprintPadding", 0.0, 0.5, 0.01, 2);
  padding_spin_->setToolTip(tr("footprint_padding: added all round"));
  footprint_error_ = new QLabel(fp);
  footprint_error_->setObjectName(QStringLiteral("footprintError"));
  footprint_error_->setStyleSheet(QString::fromLatin1(kErrorStyle));
  footprint_error_->setWordWrap(true);
  footprint_error_->hide();
  pg->addWidget(footprint_kind_, 0, 0);
  pg->addWidget(polygon_edit_, 0, 1, 1, 3);
  pg->addWidget(new QLabel(tr("robot_radius"), fp), 1, 0);
  pg->addWidget(radius_spin_, 1, 1);
  pg->addWidget(new QLabel(tr("padding"), fp), 1, 2, Qt::AlignRight);
  pg->addWidget(padding_spin_, 1, 3);
  pg->addWidget(footprint_error_, 2, 0, 1, 4);
  auto* hint = new QLabel(tr("Applies at once; the inflation reflows around the new outline."), fp);
  hint->setWordWrap(true);
  hint->setStyleSheet(QStringLiteral("color: #9aa5b4;"));
  pg->addWidget(hint, 3, 0, 1, 4);
  layout->addWidget(fp);
  connect(footprint_kind_, QOverload<int>::of(&QComboBox::activated), this,
          [this] { footprintEdited(); });
  connect(polygon_edit_, &QLineEdit::editingFinished, this, [this] { footprintEdited(); });
  for (QDoubleSpinBox* s : {radius_spin_, padding_spin_})
    connect(s, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this] { footprintEdited(); });
  layout->addStretch(1);

  setOptions(session::SessionOptions{});
}

void ControlsPanel::setOptions(const session::SessionOptions& o) {
  const QSignalBlocker b[] = {QSignalBlocker(gate_box_),        QSignalBlocker(gate_min_),
                              QSignalBlocker(gate_max_),        QSignalBlocker(mean_box_),
                              QSignalBlocker(mean_n_),          QSignalBlocker(mean_mode_),
                              QSignalBlocker(resolution_spin_), QSignalBlocker(footprint_kind_),
                              QSignalBlocker(radius_spin_),     QSignalBlocker(polygon_edit_),
                              QSignalBlocker(padding_spin_),    QSignalBlocker(mapper_box_),
                              QSignalBlocker(levels_spin_),     QSignalBlocker(distance_thresh_spin_),
                              QSignalBlocker(angle_thresh_spin_), QSignalBlocker(factor_free_spin_),
                              QSignalBlocker(factor_occupied_spin_),
                              QSignalBlocker(use_odometry_box_), QSignalBlocker(particles_spin_),
                              QSignalBlocker(linear_update_spin_),
                              QSignalBlocker(angular_update_spin_), QSignalBlocker(resample_spin_)};
  const session::ScanFilterOptions& f = o.scan_filter;
  gate_box_->setChecked(f.range_gate);
  gate_min_->setValue(f.range_gate_options.min_range);
  gate_max_->setValue(f.range_gate_options.max_range);
  mean_box_->setChecked(f.mean_filter);
  mean_n_->setValue(f.mean_filter_options.scans);
  mean_mode_->setCurrentIndex(mean_mode_->findData(static_cast<int>(f.mean_filter_options.mode)));
  active_ = session::normalized({o.mapper, o.hector, o.rbpf});
  mapper_box_->setCurrentIndex(mapper_box_->findData(static_cast<int>(o.mapper)));
  resolution_spin_->setValue(o.hector.map_resolution);
  levels_spin_->setValue(o.hector.map_multi_res_levels);
  distance_thresh_spin_->setValue(o.hector.map_update_distance_thresh);
  angle_thresh_spin_->setValue(o.hector.map_update_angle_thresh);
  factor_free_spin_->setValue(o.hector.update_factor_free);
  factor_occupied_spin_->setValue(o.hector.update_factor_occupied);
  use_odometry_box_->setChecked(o.hector.use_odometry);
  particles_spin_->setValue(o.rbpf.particles);
  linear_update_spin_->setValue(o.rbpf.linearUpdate);
  angular_update_spin_->setValue(o.rbpf.angularUpdate);
  resample_spin_->setValue(o.rbpf.resampleThreshold);
  showMapperOptions();
  const costmap::CostmapOptions& c = o.costmap_params.costmap;
  footprint_kind_->setCurrentIndex(c.footprint.empty() ? 1 : 0);
  polygon_edit_->setText(
      polygonText(c.footprint.empty() ? costmap::labRobotPolygon() : c.footprint));
  radius_spin_->setValue(c.robot_radius);
  padding_spin_->setValue(c.footprint_padding);
  polygon_edit_->setEnabled(!c.footprint.empty());
  radius_spin_->setEnabled(c.footprint.empty());
  filter_error_->hide();
  footprint_error_->hide();
  updateNote();
}

session::ScanFilterOptions ControlsPanel::scanFilter() const {
  session::ScanFilterOptions f;
  f.range_gate = gate_box_->isChecked();
  f.range_gate_options.min_range = gate_min_->value();
  f.range_gate_options.max_range = gate_max_->value();
  f.mean_filter = mean_box_->isChecked();
  f.mean_filter_options.scans = mean_n_->value();
  f.mean_filter_options.mode =
      static_cast<filter::MeanFilterOptions::Mode>(mean_mode_->currentData().toInt());
  return f;
}

void ControlsPanel::filterEdited() {
  const session::ScanFilterOptions f = scanFilter();
  if (const Status s = session::validate(f); !s) {
    filter_error_->setText(tr("Not applied: %1").arg(QString::fromStdString(s.error())));
    filter_error_->show();
    return;
  }
  filter_error_->hide();
  emit scanFilterChanged(f);
}

void ControlsPanel::footprintEdited() {
  const bool circle = footprint_kind_->currentIndex() == 1;
  polygon_edit_->setEnabled(!circle);
  radius_spin_->setEnabled(circle);
  costmap::CostmapOptions c;
  c.robot_radius = radius_spin_->value();
  c.footprint_padding = padding_spin_->value();
  if (!circle) {
    const auto polygon = costmap::parseFootprintString(polygon_edit_->text().toStdString());
    if (!polygon) {
      footprint_error_->setText(tr("Not applied: %1").arg(QString::fromStdString(polygon.error())));
      footprint_error_->show();
      return;
    }
    c.footprint = *polygon;
  }
  if (const Status s = costmap::validate(c); !s) {
    footprint_error_->setText(tr("Not applied: %1").arg(QString::fromStdString(s.error())));
    footprint_error_->show();
    return;
  }
  footprint_error_->hide();
  emit footprintChanged(c);
}

double ControlsPanel::resolution() const { return resolution_spin_->value(); }

session::MapperSettings ControlsPanel::mapperSettings() const {
  session::MapperSettings m = active_;
  m.mapper = static_cast<session::MapperKind>(mapper_box_->currentData().toInt());
  m.hector.map_resolution = resolution_spin_->value();
  m.hector.map_multi_res_levels = levels_spin_->value();
  m.hector.map_update_distance_thresh = distance_thresh_spin_->value();
  m.hector.map_update_angle_thresh = angle_thresh_spin_->value();
  m.hector.update_factor_free = factor_free_spin_->value();
  m.hector.update_factor_occupied = factor_occupied_spin_->value();
  m.hector.use_odometry = use_odometry_box_->isChecked();
  m.rbpf.particles = particles_spin_->value();
  m.rbpf.linearUpdate = linear_update_spin_->value();
  m.rbpf.angularUpdate = angular_update_spin_->value();
  m.rbpf.resampleThreshold = resample_spin_->value();
  return session::normalized(m);
}

void ControlsPanel::setMapper(session::MapperKind kind) {
  mapper_box_->setCurrentIndex(mapper_box_->findData(static_cast<int>(kind)));
}

bool ControlsPanel::showsRbpfOptions() const {
  return !rbpf_rows_.empty() && !rbpf_rows_.front()->isHidden();
}

void ControlsPanel::showMapperOptions() {
  const bool rbpf =
      static_cast<session::MapperKind>(mapper_box_->currentData().toInt()) ==
      session::MapperKind::kRbpf;
  for (QWidget* w : hector_rows_) w->setVisible(!rbpf);
  for (QWidget* w : rbpf_rows_) w->setVisible(rbpf);
}

QStringList ControlsPanel::pendingChanges() const {
  const session::MapperSettings now = mapperSettings();
  const session::MapperSettings& was = active_;
  QStringList changes;
  const auto number = [&changes](const char* name, double from, double to, const QString& unit) {
    if (std::abs(from - to) > 1e-9)
      changes << QStringLiteral("%1 %2 \u2192 %3%4")
                     .arg(QString::fromLatin1(name))
                     .arg(from, 0, 'g', 4)
                     .arg(to, 0, 'g', 4)
                     .arg(unit);
  };
  if (now.mapper != was.mapper)
    changes << tr("mapper %1 \u2192 %2")
                   .arg(mapper_box_->itemText(mapper_box_->findData(static_cast<int>(was.mapper))),
                        mapper_box_->currentText());
  const QString m = tr(" m"), rad = tr(" rad");
  number("map_resolution", was.hector.map_resolution, now.hector.map_resolution, m);
  // Options of either mapper count: they are what it starts with when chosen next.
  number("map_multi_res_levels", was.hector.map_multi_res_levels,
         now.hector.map_multi_res_levels, {});
  number("map_update_distance_thresh", was.hector.map_update_distance_thresh,
         now.hector.map_update_distance_thresh, m);
  number("map_update_angle_thresh", was.hector.map_update_angle_thresh,
         now.hector.map_update_angle_thresh, rad);
  number("update_factor_free", was.hector.update_factor_free, now.hector.update_factor_free, {});
  number("update_factor_occupied", was.hector.update_factor_occupied,
         now.hector.update_factor_occupied, {});
  if (now.hector.use_odometry != was.hector.use_odometry)
    changes << (now.hector.use_odometry ? tr("use_odometry on") : tr("use_odometry off"));
  number("particles", was.rbpf.particles, now.rbpf.particles, {});
  number("linearUpdate", was.rbpf.linearUpdate, now.rbpf.linearUpdate, m);
  number("angularUpdate", was.rbpf.angularUpdate, now.rbpf.angularUpdate, rad);
  number("resampleThreshold", was.rbpf.resampleThreshold, now.rbpf.resampleThreshold, {});
  return changes;
}

bool ControlsPanel::restartPending() const { return !pendingChanges().isEmpty(); }

QString ControlsPanel::settingsError() const {
  const Status s = session::validate(mapperSettings());
  return s ? QString() : QString::fromStdString(s.error());
}

void ControlsPanel::updateNote() {
  const QStringList changes = pendingChanges();
  const QString error = settingsError();
  settings_error_->setText(error.isEmpty() ? QString() : tr("Cannot restart: %1").arg(error));
  settings_error_->setVisible(!error.isEmpty());
  restart_button_->setEnabled(!changes.isEmpty() && error.isEmpty());
  if (!changes.isEmpty()) {
    note_->setText(tr("Pending until mapping restarts: %1. Restarting starts a new map (save "
                      "the current one first if you need it).")
                       .arg(changes.join(QStringLiteral(", "))));
  }
  note_->setVisible(!changes.isEmpty());
}

bool ControlsPanel::restartMapping() {
  const session::MapperSettings next = mapperSettings();
  if (!session::validate(next)) {
    updateNote();
    return false;
  }
  active_ = next;
  updateNote();
  emit restartRequested(active_);
  return true;
}

void ControlsPanel::showSnapshot(const session::Snapshot& s) {
  const session::ScanFilterStats& f = s.filter_stats;
  QString text;
  if (!s.mapping) {
    text = tr("Mapping is off");
  } else {
    text = tr("Mapper got %1 of %2 scans").arg(s.mapped_scans).arg(s.total_scans);
    if (f.averaged > 0 || f.window > 0)
      text += tr(" (%1 averaged into others, %2 in the window)").arg(f.averaged).arg(f.window);
    if (gate_box_->isChecked())
      text += tr("; the gate cleared %1 readings of the last scan").arg(f.last_gated);
    if (s.map) text += tr("; map cells %1 m").arg(s.map->resolution, 0, 'g', 3);
  }
  setTextIfChanged(filter_status_, text);
}

QString ControlsPanel::noteText() const { return note_->isHidden() ? QString() : note_->text(); }
QString ControlsPanel::statusText() const { return filter_status_->text(); }
QString ControlsPanel::footprintError() const {
  return footprint_error_->isHidden() ? QString() : footprint_error_->text();
}

}  // namespace lidarmap::app
