#include "measure_panel.h"

#include <QAction>
#include <QActionGroup>
#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QRegularExpression>
#include <QTableWidget>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>

#include "map_view.h"

namespace lidarmap::app {

namespace {

constexpr double kPi = 3.14159265358979323846;

QString kindText(measure::MeasurementKind kind) {
  switch (kind) {
    case measure::MeasurementKind::kDistance:
      return MeasurePanel::tr("Distance");
    case measure::MeasurementKind::kPolyline:
      return MeasurePanel::tr("Polyline");
    case measure::MeasurementKind::kAngle:
      return MeasurePanel::tr("Angle");
  }
  return {};
}

class AddCommand : public QUndoCommand {
 public:
  AddCommand(MeasurePanel* panel, int row, measure::NumberedMeasurement item)
      : panel_(panel), row_(row), item_(std::move(item)) {
    setText(MeasurePanel::tr("Add %1 %2").arg(kindText(item_.measurement.kind)).arg(item_.id));
  }
  void redo() override { panel_->insertItem(row_, item_); }
  void undo() override { panel_->eraseItem(row_); }

 private:
  MeasurePanel* panel_;
  int row_;
  measure::NumberedMeasurement item_;
};

class RemoveCommand : public QUndoCommand {
 public:
  RemoveCommand(MeasurePanel* panel, int row) : panel_(panel), row_(row), item_(panel->item(row)) {
    setText(MeasurePanel::tr("Remove %1 %2").arg(kindText(item_.measurement.kind)).arg(item_.id));
  }
  void redo() override { panel_->eraseItem(row_); }
  void undo() override { panel_->insertItem(row_, item_); }

 private:
  MeasurePanel* panel_;
  int row_;
  measure::NumberedMeasurement item_;
};

class EditCommand : public QUndoCommand {
 public:
  EditCommand(MeasurePanel* panel, int row, std::vector<measure::MapPoint> after)
      : panel_(panel),
        row_(row),
        before_(panel->item(row).measurement.points),
        after_(std::move(after)) {
    setText(MeasurePanel::tr("Edit the points of %1").arg(panel->item(row).id));
  }
  void redo() override { panel_->replacePoints(row_, after_); }
  void undo() override { panel_->replacePoints(row_, before_); }

 private:
  MeasurePanel* panel_;
  int row_;
  std::vector<measure::MapPoint> before_, after_;
};

class ClearCommand : public QUndoCommand {
 public:
  explicit ClearCommand(MeasurePanel* panel) : panel_(panel), before_(panel->items()) {
    setText(MeasurePanel::tr("Clear the measurements"));
  }
  void redo() override { panel_->replaceAll({}); }
  void undo() override { panel_->replaceAll(before_); }

 private:
  MeasurePanel* panel_;
  std::vector<measure::NumberedMeasurement> before_;
};

}  // namespace

MeasurePanel::MeasurePanel(widgets::MapView* view, QWidget* parent)
    : QWidget(parent), view_(view), undo_(new QUndoStack(this)) {
  widgets::MeasureOverlay* overlay = view_->measureOverlay();

  tools_ = new QActionGroup(this);
  tools_->setExclusive(false);  // exclusive by hand below, so that a tool can be unchecked
  const auto tool = [this](const QString& text, const QString& tip, const QKeySequence& key,
                           widgets::MeasureTool t) {
    auto* a = new QAction(text, this);
    a->setCheckable(true);
    a->setShortcut(key);
    a->setToolTip(tip);
    a->setData(static_cast<int>(t));
    tools_->addAction(a);
    connect(a, &QAction::triggered, this, [this, a, t](bool on) {
      view_->measureOverlay()->setTool(on ? t : widgets::MeasureTool::kNone);
      if (on) view_->setFocus(Qt::OtherFocusReason);  // Esc and Enter go to the map
      (void)a;
    });
    return a;
  };
  distance_action_ =
      tool(tr("Distance"), tr("Measure the distance between two points (click twice; Esc cancels)"),
           QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_M),  // not Ctrl+Alt+D: "show desktop"
           widgets::MeasureTool::kDistance);
  polyline_action_ = tool(
      tr("Polyline"),
      tr("Measure a polyline's length (click its points, Enter or double click ends; Esc cancels)"),
      QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_P), widgets::MeasureTool::kPolyline);
  angle_action_ = tool(tr("Angle"),
                       tr("Measure the angle between two segments (click a point, the vertex, a "
                          "point; Esc cancels)"),
                       QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_A), widgets::MeasureTool::kAngle);
  snap_action_ = new QAction(tr("Snap to Walls"), this);
  snap_action_->setCheckable(true);
  snap_action_->setChecked(overlay->snapToWalls());
  snap_action_->setToolTip(
      tr("Put each point on the nearest occupied cell within %1 cm of the click")
          .arg(overlay->snapOptions().radius * 100.0, 0, 'f', 0));
  connect(snap_action_, &QAction::toggled, overlay, &widgets::MeasureOverlay::setSnapToWalls);
  connect(overlay, &widgets::MeasureOverlay::toolChanged, this, &MeasurePanel::onToolChanged);
  connect(overlay, &widgets::MeasureOverlay::measurementFinished, this,
          &MeasurePanel::addMeasurement);

  table_ = new QTableWidget(0, 5, this);
  table_->setObjectName(QStringLiteral("measurementsTable"));
  table_->setHorizontalHeaderLabels(
      {tr("#"), tr("Kind"), tr("Value"), tr("\u00b1 U (k=2)"), tr("Points (x y; \u2026 m)")});
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->horizontalHeader()->setSectionResizeMode(kIdColumn, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(kKindColumn, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(kValueColumn, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(kUncertaintyColumn,
                                                   QHeaderView::ResizeToContents);
  table_->setToolTip(tr(
      "U = 2\u03c3 from the map's cell size (res/\u221a12) and the LMS100's noise (\u03c3 12 mm, "
      "systematic \u00b130 mm) per point. Double click the points to edit them."));
  connect(table_, &QTableWidget::cellChanged, this, &MeasurePanel::onCellChanged);
  connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          &MeasurePanel::pushToView);

  remove_button_ = new QPushButton(tr("Remove"), this);
  remove_button_->setObjectName(QStringLiteral("removeMeasurement"));
  connect(remove_button_, &QPushButton::clicked, this, &MeasurePanel::removeSelected);
  clear_button_ = new QPushButton(tr("Clear"), this);
  connect(clear_button_, &QPushButton::clicked, this, &MeasurePanel::clearAll);
  export_button_ = new QPushButton(tr("Export CSV\u2026"), this);
  export_button_->setObjectName(QStringLiteral("exportMeasurements"));
  connect(export_button_, &QPushButton::clicked, this, &MeasurePanel::exportCsvDialog);
  auto* removeShortcut = new QAction(this);
  removeShortcut->setShortcut(QKeySequence::Delete);
  removeShortcut->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  connect(removeShortcut, &QAction::triggered, this, &MeasurePanel::removeSelected);
  table_->addAction(removeShortcut);

  message_ = new QLabel(this);
  message_->setWordWrap(true);
  message_->setObjectName(QStringLiteral("measureMessage"));
  message_->setText(
      tr("Choose Distance, Polyline or Angle in the Measure toolbar and click on "
         "the map."));
  message_->setStyleSheet(QStringLiteral("color: #8d97a5;"));

  auto* buttons = new QHBoxLayout;
  buttons->addWidget(remove_button_);
  buttons->addWidget(clear_button_);
  buttons->addStretch(1);
  buttons->addWidget(export_button_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  layout->addWidget(table_, 1);
  layout->addLayout(buttons);
  layout->addWidget(message_);
  refresh();
}

QList<QAction*> MeasurePanel::toolActions() const {
  return {distance_action_, polyline_action_, angle_action_, snap_action_};
}

measure::UncertaintyModel MeasurePanel::model() const { return view_->measureOverlay()->model(); }

Result<measure::MeasuredValue> MeasurePanel::value(int row) const {
  return measure::evaluate(items_.at(row).measurement, model());
}

QString MeasurePanel::message() const { return message_->text(); }

void MeasurePanel::showMessage(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? QStringLiteral("color: #e05d5d;")
                                : QStringLiteral("color: #8d97a5;"));
}

void MeasurePanel::addMeasurement(const measure::Measurement& m) {
  if (const Status s = measure::validate(m); !s) {
    showMessage(tr("Not added: %1").arg(QString::fromStdString(s.error())), true);
    return;
  }
  undo_->push(new AddCommand(this, count(), {next_id_++, m}));
}

void MeasurePanel::removeRow(int row) {
  if (row < 0 || row >= count()) return;
  undo_->push(new RemoveCommand(this, row));
}

void MeasurePanel::removeSelected() {
  const QModelIndexList rows = table_->selectionModel()->selectedRows();
  if (rows.isEmpty()) return;
  removeRow(rows.first().row());
}

void MeasurePanel::clearAll() {
  if (items_.empty()) return;
  undo_->push(new ClearCommand(this));
}

bool MeasurePanel::setPoints(int row, const std::vector<measure::MapPoint>& points,
                             QString* error) {
  if (row < 0 || row >= count()) {
    if (error) *error = tr("no measurement %1").arg(row + 1);
    return false;
  }
  const measure::Measurement m{items_[row].measurement.kind, points};
  if (const Status s = measure::validate(m); !s) {
    if (error) *error = QString::fromStdString(s.error());
    return false;
  }
  undo_->push(new EditCommand(this, row, points));
  return true;
}

void MeasurePanel::insertItem(int row, const measure::NumberedMeasurement& item) {
  items_.insert(items_.begin() + std::clamp(row, 0, count()), item);
  refresh();
}

void MeasurePanel::eraseItem(int row) {
  if (row < 0 || row >= count()) return;
  items_.erase(items_.begin() + row);
  refresh();
}

void MeasurePanel::replacePoints(int row, const std::vector<measure::MapPoint>& points) {
  if (row < 0 || row >= count()) return;
  items_[row].measurement.points = points;
  refresh();
}

void MeasurePanel::replaceAll(const std::vector<measure::NumberedMeasurement>& items) {
  items_ = items;
  refresh();
}

QString MeasurePanel::formatPoints(const std::vector<measure::MapPoint>& points) {
  QStringList parts;
  for (const measure::MapPoint& p : points)
    parts << QStringLiteral("%1 %2").arg(p.x, 0, 'f', 3).arg(p.y, 0, 'f', 3);
  return parts.join(QStringLiteral("; "));
}

bool MeasurePanel::parsePoints(const QString& text, std::vector<measure::MapPoint>* points) {
  points->clear();
  const QStringList parts = text.split(QLatin1Char(';'), Qt::SkipEmptyParts);
  for (const QString& part : parts) {
    const QStringList xy =
        part.trimmed().split(QRegularExpression(QStringLiteral("[\\s,]+")), Qt::SkipEmptyParts);
    if (xy.size() != 2) return false;
    bool ok_x = false, ok_y = false;
    // '.' always; a real minus sign too (what the GUI shows elsewhere).
    QString sx = xy[0], sy = xy[1];
    sx.replace(QChar(0x2212), QLatin1Char('-'));
    sy.replace(QChar(0x2212), QLatin1Char('-'));
    const double x = QLocale::c().toDouble(sx, &ok_x);
    const double y = QLocale::c().toDouble(sy, &ok_y);
    if (!ok_x || !ok_y || !std::isfinite(x) || !std::isfinite(y)) return false;
    points->push_back({x, y});
  }
  return !points->empty();
}

void MeasurePanel::refresh() {
  filling_ = true;
  const int selected = table_->selectionModel()->selectedRows().isEmpty()
                           ? -1
                           : table_->selectionModel()->selectedRows().first().row();
  table_->setRowCount(count());
  const measure::UncertaintyModel m = model();
  for (int row = 0; row < count(); ++row) {
    const measure::NumberedMeasurement& it = items_[row];
    const auto v = measure::evaluate(it.measurement, m);
    const bool angle = it.measurement.kind == measure::MeasurementKind::kAngle;
    const double f = angle ? 180.0 / kPi : 1.0;
    const QString unit = angle ? QStringLiteral("\u00b0") : QStringLiteral(" m");
    const int decimals = angle ? 2 : 3;
    const auto cell = [&](int column, const QString& text, bool editable) {
      auto* c = table_->item(row, column);
      if (!c) {
        c = new QTableWidgetItem;
        table_->setItem(row, column, c);
      }
      c->setText(text);
      c->setFlags(editable ? Qt::ItemIsSelectable | Qt::ItemIsEnabled | Qt::ItemIsEditable
                           : Qt::ItemIsSelectable | Qt::ItemIsEnabled);
      if (column == kValueColumn || column == kUncertaintyColumn || column == kIdColumn)
        c->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    };
    cell(kIdColumn, QString::number(it.id), false);
    cell(kKindColumn, kindText(it.measurement.kind), false);
    cell(kValueColumn, v ? QString::number(v->value * f, 'f', decimals) + unit : tr("invalid"),
         false);
    cell(kUncertaintyColumn,
         v ? QStringLiteral("\u00b1 ") + QString::number(v->expanded * f, 'f', decimals) + unit
           : QString(),
         false);
    cell(kPointsColumn, formatPoints(it.measurement.points), true);
  }
  if (selected >= 0 && selected < count()) table_->selectRow(selected);
  filling_ = false;
  remove_button_->setEnabled(count() > 0);
  clear_button_->setEnabled(count() > 0);
  export_button_->setEnabled(count() > 0);
  pushToView();
  emit changed();
}

void MeasurePanel::pushToView() {
  const measure::UncertaintyModel m = model();
  const QModelIndexList rows = table_->selectionModel()->selectedRows();
  const int selected = rows.isEmpty() ? -1 : rows.first().row();
  std::vector<widgets::ShownMeasurement> shown;
  for (int row = 0; row < count(); ++row) {
    widgets::ShownMeasurement s;
    s.id = items_[row].id;
    s.measurement = items_[row].measurement;
    if (const auto v = measure::evaluate(s.measurement, m))
      s.label = widgets::MeasureOverlay::formatValue(s.measurement.kind, *v);
    s.selected = row == selected;
    shown.push_back(std::move(s));
  }
  view_->measureOverlay()->setMeasurements(shown);
}

void MeasurePanel::onCellChanged(int row, int column) {
  if (filling_ || column != kPointsColumn || row < 0 || row >= count()) return;
  std::vector<measure::MapPoint> points;
  QString error;
  const QString text = table_->item(row, column)->text();
  if (!parsePoints(text, &points)) {
    error = tr("write the points as \"x y; x y\" in metres");
  } else if (setPoints(row, points, &error)) {
    showMessage(tr("Measurement %1 edited (Ctrl+Z undoes it)").arg(items_[row].id), false);
    return;
  }
  showMessage(tr("Points not changed: %1").arg(error), true);
  refresh();  // back to the points the measurement has
}

void MeasurePanel::onToolChanged(widgets::MeasureTool tool) {
  for (QAction* a : tools_->actions()) a->setChecked(a->data().toInt() == static_cast<int>(tool));
}

bool MeasurePanel::exportCsv(const QString& path, QString* error) {
  const Status s = measure::writeMeasurementsCsv(path.toStdString(), items_, model());
  const QString text =
      s ? tr("%1 measurements written to %2").arg(count()).arg(QDir::toNativeSeparators(path))
        : tr("The CSV was not written: %1").arg(QString::fromStdString(s.error()));
  showMessage(text, !s);
  if (!s && error) *error = QString::fromStdString(s.error());
  emit exported(path, s.ok(), text);
  return s.ok();
}

void MeasurePanel::exportCsvDialog() {
  const QString dir = last_dir_.isEmpty() ? QDir::homePath() : last_dir_;
  const QString suggested = QDir(dir).filePath(
      QStringLiteral("measurements-%1.csv")
          .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"))));
  QString path = QFileDialog::getSaveFileName(this, tr("Export Measurements"), suggested,
                                              tr("CSV files (*.csv)"));
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".csv");
  last_dir_ = QFileInfo(path).absolutePath();
  exportCsv(path);
}

}  // namespace lidarmap::app
