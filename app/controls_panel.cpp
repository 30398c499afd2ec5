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

  // The map.
  auto* map = new QGroupBox(tr("Map"), this);
  auto* mg = new QGridLayout(map);
  resolution_spin_ = metreSpin(map, "mapResolution", kMinResolution, kMaxResolution, 0.01, 3);
  resolution_spin_->setToolTip(tr("map_resolution: the size of the finest map cells"));
  restart_button_ = new QPushButton(tr("Restart mapping"), map);
  restart_button_->setObjectName(QStringLiteral("restartMappingButton"));
  restart_button_->setToolTip(tr("Start a new map with these settings; the source goes on"));
  restart_button_->setEnabled(false);
  note_ = new QLabel(map);
  note_->setObjectName(QStringLiteral("restartNote"));
  note_->setWordWrap(true);
  note_->setStyleSheet(QString::fromLatin1(kNoteStyle));
  note_->hide();
  mg->addWidget(new QLabel(tr("map_resolution"), map), 0, 0);
  mg->addWidget(resolution_spin_, 0, 1);
  mg->addWidget(restart_button_, 0, 2);
  mg->addWidget(note_, 1, 0, 1, 3);
  layout->addWidget(map);
  connect(resolution_spin_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
          [this] { updateNote(); });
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
                              QSignalBlocker(padding_spin_)};
  const session::ScanFilterOptions& f = o.scan_filter;
  gate_box_->setChecked(f.range_gate);
  gate_min_->setValue(f.range_gate_options.min_range);
  gate_max_->setValue(f.range_gate_options.max_range);
  mean_box_->setChecked(f.mean_filter);
  mean_n_->setValue(f.mean_filter_options.scans);
  mean_mode_->setCurrentIndex(mean_mode_->findData(static_cast<int>(f.mean_filter_options.mode)));
  active_resolution_ = o.hector.map_resolution;
  resolution_spin_->setValue(o.hector.map_resolution);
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

bool ControlsPanel::restartPending() const {
  return std::abs(resolution_spin_->value() - active_resolution_) > 1e-9;
}

void ControlsPanel::updateNote() {
  const bool pending = restartPending();
  restart_button_->setEnabled(pending);
  if (pending) {
    note_->setText(tr("map_resolution %1 m takes effect when mapping restarts (mapping goes on at "
                      "%2 m until then). Restarting starts a new map: save the current one first "
                      "if you need it.")
                       .arg(resolution_spin_->value(), 0, 'g', 3)
                       .arg(active_resolution_, 0, 'g', 3));
  }
  note_->setVisible(pending);
}

void ControlsPanel::restartMapping() {
  active_resolution_ = resolution_spin_->value();
  updateNote();
  emit restartRequested(active_resolution_);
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
