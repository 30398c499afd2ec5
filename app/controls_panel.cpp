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
#include <memory>
#include <optional>
#include <string>
#include <variant>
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
  offset_auto_ = new QCheckBox(tr("Range offset from walls"), filters);
  offset_auto_->setObjectName(QStringLiteral("rangeOffsetAuto"));
  offset_auto_->setToolTip(
      tr("Estimates the scanner's systematic range error (the LMS100 datasheet allows \u00b130 mm "
         "per device) from the bend it gives straight walls, and subtracts it from every "
         "reading. Until the estimate is ready, and when this is off, the fixed offset is "
         "subtracted (e.g. the mean error of the wall RMSE test at a known distance)."));
  offset_mm_ = new QDoubleSpinBox(filters);
  offset_mm_->setObjectName(QStringLiteral("rangeOffsetFixed"));
  offset_mm_->setRange(-500.0, 500.0);
  offset_mm_->setDecimals(1);
  offset_mm_->setSingleStep(1.0);
  offset_mm_->setSuffix(tr(" mm"));
  offset_mm_->setKeyboardTracking(false);
  fg->addWidget(offset_auto_, 2, 0, 1, 2);
  fg->addWidget(new QLabel(tr("fixed"), filters), 2, 3, Qt::AlignRight);
  fg->addWidget(offset_mm_, 2, 4);
  filter_error_ = new QLabel(filters);
  filter_error_->setObjectName(QStringLiteral("filterError"));
  filter_error_->setStyleSheet(QString::fromLatin1(kErrorStyle));
  filter_error_->setWordWrap(true);
  filter_error_->hide();
  fg->addWidget(filter_error_, 3, 0, 1, 5);
  filter_status_ = new QLabel(filters);
  filter_status_->setObjectName(QStringLiteral("filterStatus"));
  filter_status_->setWordWrap(true);
  fg->addWidget(filter_status_, 4, 0, 1, 5);
  layout->addWidget(filters);
  connect(gate_box_, &QCheckBox::toggled, this, [this] { filterEdited(); });
  connect(mean_box_, &QCheckBox::toggled, this, [this] { filterEdited(); });
  connect(offset_auto_, &QCheckBox::toggled, this, [this] { filterEdited(); });
  connect(offset_mm_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
          [this] { filterEdited(); });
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
  for (const slam::MapperType* t : slam::MapperRegistry::global().types()) {
    mapper_box_->addItem(QString::fromStdString(t->title), QString::fromStdString(t->name));
    mapper_box_->setItemData(mapper_box_->count() - 1, QString::fromStdString(t->description),
                             Qt::ToolTipRole);
  }
  mapper_box_->setToolTip(
      tr("The mapper a restart starts; the toolbar's Mapper box shows the one "
         "running"));
  resolution_spin_ = metreSpin(map, "mapResolution", kMinResolution, kMaxResolution, 0.01, 3);
  resolution_spin_->setToolTip(
      tr("map_resolution: the size of the finest map cells, whichever mapper runs (the particle "
         "filter's delta)"));
  mg->addWidget(new QLabel(tr("mapper"), map), 0, 0);
  mg->addWidget(mapper_box_, 0, 1);
  mg->addWidget(new QLabel(tr("map_resolution"), map), 1, 0);
  mg->addWidget(resolution_spin_, 1, 1);

  // Each mapper's rows, from the options its description marks as controls (names, ranges and
  // help as its options say). One grid for all rows, so that the fields line up; the rows of
  // the mappers not chosen are hidden.
  int next_row = 2;
  for (const slam::MapperType* t : slam::MapperRegistry::global().types()) {
    MapperRows rows;
    rows.mapper = t->name;
    const std::unique_ptr<slam::MapperOptions> defaults = t->defaults();
    for (const slam::OptionSpec& spec : defaults->describe()) {
      if (!spec.control) continue;
      const QString name = QString::fromStdString(spec.name);
      const QString tip = QString::fromStdString(spec.help);
      const QString object = QString::fromStdString(t->name + "." + spec.name);
      const QString suffix =
          spec.unit.empty() ? QString() : QStringLiteral(" ") + QString::fromStdString(spec.unit);
      QWidget* field = nullptr;
      switch (spec.type) {
        case slam::OptionType::kBool: {
          auto* box = new QCheckBox(name, map);
          connect(box, &QCheckBox::toggled, this, [this] { updateNote(); });
          field = box;
          break;
        }
        case slam::OptionType::kInt: {
          auto* spin = new QSpinBox(map);
          spin->setRange(static_cast<int>(spec.min), static_cast<int>(spec.max));
          spin->setSingleStep(spec.step > 0 ? static_cast<int>(spec.step) : 1);
          spin->setSuffix(suffix);
          spin->setKeyboardTracking(false);
          connect(spin, QOverload<int>::of(&QSpinBox::valueChanged), this,
                  [this] { updateNote(); });
          field = spin;
          break;
        }
        case slam::OptionType::kDouble: {
          auto* spin = new QDoubleSpinBox(map);
          spin->setRange(spec.min, spec.max);
          spin->setSingleStep(spec.step > 0 ? spec.step : 1.0);
          spin->setDecimals(spec.decimals);
          spin->setSuffix(suffix);
          spin->setKeyboardTracking(false);
          connect(spin, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
                  [this] { updateNote(); });
          field = spin;
          break;
        }
        case slam::OptionType::kChoice: {
          auto* box = new QComboBox(map);
          for (const std::string& c : spec.choices) box->addItem(QString::fromStdString(c));
          connect(box, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
                  [this] { updateNote(); });
          field = box;
          break;
        }
      }
      field->setObjectName(object);
      field->setToolTip(tip);
      if (spec.type == slam::OptionType::kBool) {
        mg->addWidget(field, next_row++, 0, 1, 2);
      } else {
        auto* label = new QLabel(name, map);
        label->setToolTip(tip);
        mg->addWidget(label, next_row, 0);
        mg->addWidget(field, next_row++, 1);
        rows.widgets.push_back(label);
      }
      rows.widgets.push_back(field);
      rows.options.push_back({spec, field});
    }
    mapper_rows_.push_back(std::move(rows));
  }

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
  std::vector<QObject*> blocked = {gate_box_,    gate_min_,     gate_max_,        mean_box_,
                                   mean_n_,      mean_mode_,    resolution_spin_, footprint_kind_,
                                   radius_spin_, polygon_edit_, padding_spin_,    mapper_box_,
                                   offset_auto_, offset_mm_};
  for (const MapperRows& rows : mapper_rows_)
    for (const OptionRow& row : rows.options) blocked.push_back(row.field);
  std::vector<std::unique_ptr<QSignalBlocker>> blockers;
  for (QObject* object : blocked) blockers.push_back(std::make_unique<QSignalBlocker>(object));
  const session::ScanFilterOptions& f = o.scan_filter;
  gate_box_->setChecked(f.range_gate);
  gate_min_->setValue(f.range_gate_options.min_range);
  gate_max_->setValue(f.range_gate_options.max_range);
  mean_box_->setChecked(f.mean_filter);
  mean_n_->setValue(f.mean_filter_options.scans);
  mean_mode_->setCurrentIndex(mean_mode_->findData(static_cast<int>(f.mean_filter_options.mode)));
  offset_auto_->setChecked(f.estimate_range_offset);
  offset_mm_->setValue(f.range_offset * 1000.0);
  active_ = session::normalized(o.mappers);
  mapper_box_->setCurrentIndex(mapper_box_->findData(QString::fromStdString(active_.mapper)));
  resolution_spin_->setValue(active_.resolution());
  for (const MapperRows& rows : mapper_rows_) {
    const slam::MapperConfig* config = active_.find(rows.mapper);
    if (!config) continue;
    for (const OptionRow& row : rows.options) {
      if (const std::optional<slam::OptionValue> v = config->options().get(row.spec.name))
        showFieldValue(row, *v);
    }
  }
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
  f.estimate_range_offset = offset_auto_->isChecked();
  f.range_offset = offset_mm_->value() / 1000.0;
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

slam::OptionValue ControlsPanel::fieldValue(const OptionRow& row) {
  switch (row.spec.type) {
    case slam::OptionType::kBool:
      return static_cast<QCheckBox*>(row.field)->isChecked() ? 1.0 : 0.0;
    case slam::OptionType::kInt:
      return static_cast<double>(static_cast<QSpinBox*>(row.field)->value());
    case slam::OptionType::kDouble:
      return static_cast<QDoubleSpinBox*>(row.field)->value();
    case slam::OptionType::kChoice:
      return static_cast<QComboBox*>(row.field)->currentText().toStdString();
  }
  return 0.0;
}

void ControlsPanel::showFieldValue(const OptionRow& row, const slam::OptionValue& value) {
  const double* number = std::get_if<double>(&value);
  switch (row.spec.type) {
    case slam::OptionType::kBool:
      if (number) static_cast<QCheckBox*>(row.field)->setChecked(*number != 0.0);
      break;
    case slam::OptionType::kInt:
      if (number)
        static_cast<QSpinBox*>(row.field)->setValue(static_cast<int>(std::lround(*number)));
      break;
    case slam::OptionType::kDouble:
      if (number) static_cast<QDoubleSpinBox*>(row.field)->setValue(*number);
      break;
    case slam::OptionType::kChoice:
      if (const std::string* text = std::get_if<std::string>(&value)) {
        auto* box = static_cast<QComboBox*>(row.field);
        box->setCurrentIndex(box->findText(QString::fromStdString(*text)));
      }
      break;
  }
}

session::MapperSettings ControlsPanel::mapperSettings() const {
  session::MapperSettings m = active_;
  m.mapper = mapper_box_->currentData().toString().toStdString();
  for (const MapperRows& rows : mapper_rows_) {
    slam::MapperConfig* config = m.find(rows.mapper);
    if (!config) continue;
    for (const OptionRow& row : rows.options) {
      const slam::OptionValue shown = fieldValue(row);
      // A field shows a value rounded to its decimals (kf_dist_angular's 0.1745 as 0.175 with
      // three): a value it shows unchanged is the one in force, not a change to the rounding.
      if (row.spec.type == slam::OptionType::kDouble) {
        const std::optional<slam::OptionValue> active = config->options().get(row.spec.name);
        const double* a = active ? std::get_if<double>(&*active) : nullptr;
        const double scale = std::pow(10.0, row.spec.decimals);
        if (a && std::abs(std::get<double>(shown) - std::round(*a * scale) / scale) < 1e-12)
          continue;
      }
      // The fields take only values of their option's kind, so set() cannot fail here.
      config->options().set(row.spec.name, shown);
    }
  }
  m.setResolution(resolution_spin_->value());
  return session::normalized(m);
}

void ControlsPanel::setMapper(const std::string& name) {
  mapper_box_->setCurrentIndex(mapper_box_->findData(QString::fromStdString(name)));
}

std::string ControlsPanel::shownMapper() const {
  return mapper_box_->currentData().toString().toStdString();
}

void ControlsPanel::showMapperOptions() {
  const std::string chosen = shownMapper();
  for (const MapperRows& rows : mapper_rows_)
    for (QWidget* w : rows.widgets) w->setVisible(rows.mapper == chosen);
}

QStringList ControlsPanel::pendingChanges() const {
  const session::MapperSettings now = mapperSettings();
  const session::MapperSettings& was = active_;
  QStringList changes;
  const auto title = [this](const std::string& name) {
    return mapper_box_->itemText(mapper_box_->findData(QString::fromStdString(name)));
  };
  if (now.mapper != was.mapper)
    changes << tr("mapper %1 \u2192 %2").arg(title(was.mapper), title(now.mapper));
  const auto number = [](double x) { return QString::number(x, 'g', 4); };
  if (std::abs(was.resolution() - now.resolution()) > 1e-9)
    changes << QStringLiteral("map_resolution %1 \u2192 %2 m")
                   .arg(number(was.resolution()), number(now.resolution()));
  // Options of every mapper count: they are what it starts with when chosen next. Those of a
  // mapper other than the chosen one are named with it.
  for (const MapperRows& rows : mapper_rows_) {
    const slam::MapperConfig* from = was.find(rows.mapper);
    const slam::MapperConfig* to = now.find(rows.mapper);
    if (!from || !to) continue;
    const QString prefix =
        rows.mapper == now.mapper ? QString() : title(rows.mapper) + QStringLiteral(": ");
    for (const OptionRow& row : rows.options) {
      const std::optional<slam::OptionValue> a = from->options().get(row.spec.name);
      const std::optional<slam::OptionValue> b = to->options().get(row.spec.name);
      if (!a || !b) continue;
      const QString name = QString::fromStdString(row.spec.name);
      const double* x = std::get_if<double>(&*a);
      const double* y = std::get_if<double>(&*b);
      if (row.spec.type == slam::OptionType::kBool && x && y) {
        if ((*x != 0.0) != (*y != 0.0))
          changes << prefix + name + (*y != 0.0 ? tr(" on") : tr(" off"));
      } else if (x && y) {
        if (std::abs(*x - *y) > 1e-9) {
          const QString unit = row.spec.unit.empty()
                                   ? QString()
                                   : QStringLiteral(" ") + QString::fromStdString(row.spec.unit);
          changes << prefix + QStringLiteral("%1 %2 \u2192 %3%4")
                                  .arg(name, number(*x), number(*y), unit);
        }
      } else if (*a != *b) {
        changes << prefix + QStringLiteral("%1 %2 \u2192 %3")
                                .arg(name,
                                     QString::fromStdString(slam::formatOptionValue(row.spec, *a)),
                                     QString::fromStdString(slam::formatOptionValue(row.spec, *b)));
      }
    }
  }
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
    if (f.range_offset_std > 0.0)
      text += tr("; range offset %1 \u00b1 %2 mm (from %3 wall stretches)")
                  .arg(f.range_offset * 1000.0, 0, 'f', 1)
                  .arg(f.range_offset_std * 1000.0, 0, 'f', 1)
                  .arg(f.offset_stretches);
    else if (f.offset_implausible)
      text += tr("; range offset from walls %1 mm: beyond \u00b135 mm, not applied")
                  .arg(f.offset_estimate * 1000.0, 0, 'f', 1);
    if (f.range_offset_std <= 0.0 && f.range_offset != 0.0)
      text += tr("; range offset %1 mm").arg(f.range_offset * 1000.0, 0, 'f', 1);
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
