// MainWindow's map editing: the Edit Map toolbar, the edit list on the shared undo stack, the
// edit file and the navigation set export (map, keepout mask, speed mask, filter parameters).

#include <QAction>
#include <QActionGroup>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QLabel>
#include <QMenu>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoCommand>
#include <QUndoStack>

#include "edit/edit_file.h"
#include "edit/nav_masks.h"
#include "edit_overlay.h"
#include "export_task.h"
#include "main_window.h"
#include "map_view.h"
#include "mapping_worker.h"
#include "measure_panel.h"
#include "session/map_image.h"

namespace lidarmap::app {

namespace {

using widgets::EditTool;

// One change of the edit list: the list before and after it (lists are small).
class EditCommand : public QUndoCommand {
 public:
  EditCommand(MainWindow* w, edit::MapEdits before, edit::MapEdits after, const QString& text)
      : QUndoCommand(text), w_(w), before_(std::move(before)), after_(std::move(after)) {}
  void redo() override { w_->applyMapEdits(after_); }
  void undo() override { w_->applyMapEdits(before_); }

 private:
  MainWindow* w_;
  edit::MapEdits before_, after_;
};

struct ToolEntry {
  EditTool tool;
  const char* name;
  const char* text;
  const char* tip;
};

const ToolEntry kTools[] = {
    {EditTool::kErase, "editErase", "Erase",
     "Two clicks: a rectangle painted with the paint value (free or unknown), e.g. over a "
     "person's ghost"},
    {EditTool::kPolygon, "editPolygon", "Polygon",
     "Clicks, then Enter or a right click: a polygon painted with the paint value"},
    {EditTool::kWallLine, "editWall", "Wall",
     "Clicks (snapping to walls), then Enter: an occupied line, e.g. to close a glass wall"},
    {EditTool::kFill, "editFill", "Fill",
     "One click: the connected region of the same kind takes the paint value"},
    {EditTool::kCrop, "editCrop", "Crop", "Two clicks: the corners of the rectangle to keep"},
    {EditTool::kStraighten, "editStraighten", "Straighten",
     "Two clicks along a wall: the map (and the path) turn so that it is horizontal"},
    {EditTool::kOrigin, "editOrigin", "Origin", "One click: the map origin moves there"},
    {EditTool::kKeepout, "editKeepout", "Keepout",
     "Clicks, then Enter: a keepout zone (lethal in the costmap, occupied in the keepout mask)"},
    {EditTool::kSpeed, "editSpeed", "Speed",
     "Clicks, then Enter: a speed-limit zone with the limit in the box (percent)"},
};

QString editText(const edit::MapEdit& e) {
  return QObject::tr("Map edit: %1").arg(QString::fromLatin1(edit::editKindName(e.kind)));
}

}  // namespace

void MainWindow::createEditToolbar() {
  widgets::EditOverlay* overlay = map_view_->editOverlay();
  QToolBar* bar = addToolBar(tr("Edit Map"));
  bar->setObjectName(QStringLiteral("editMapBar"));
  bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
  bar->addWidget(new QLabel(tr(" Edit map "), bar));
  auto* group = new QActionGroup(this);
  group->setExclusionPolicy(QActionGroup::ExclusionPolicy::ExclusiveOptional);
  for (const ToolEntry& t : kTools) {
    QAction* a = bar->addAction(tr(t.text));
    a->setObjectName(QString::fromLatin1(t.name));
    a->setToolTip(tr(t.tip));
    a->setCheckable(true);
    group->addAction(a);
    const EditTool tool = t.tool;
    connect(a, &QAction::toggled, overlay, [overlay, tool](bool on) {
      if (on) {
        overlay->setTool(tool);
      } else if (overlay->tool() == tool) {
        overlay->setTool(EditTool::kNone);
      }
    });
    connect(overlay, &widgets::EditOverlay::toolChanged, a,
            [a, tool](EditTool now) { a->setChecked(now == tool); });
  }
  bar->addSeparator();
  auto* value = new QComboBox(bar);
  value->setObjectName(QStringLiteral("editPaintValue"));
  value->setToolTip(tr("What Erase, Polygon and Fill paint"));
  value->addItem(tr("Free"), 0);
  value->addItem(tr("Unknown"), -1);
  value->addItem(tr("Occupied"), 100);
  bar->addWidget(value);
  connect(value, QOverload<int>::of(&QComboBox::currentIndexChanged), overlay,
          [overlay, value](int) { overlay->setPaintValue(value->currentData().toInt()); });
  auto* speed = new QDoubleSpinBox(bar);
  speed->setObjectName(QStringLiteral("editSpeedLimit"));
  speed->setToolTip(tr("The speed limit of new speed zones, percent of the maximum speed"));
  speed->setRange(1.0, 100.0);
  speed->setDecimals(0);
  speed->setSuffix(tr(" %"));
  speed->setValue(overlay->speedLimit());
  bar->addWidget(speed);
  connect(speed, QOverload<double>::of(&QDoubleSpinBox::valueChanged), overlay,
          &widgets::EditOverlay::setSpeedLimit);
  QAction* cells = bar->addAction(tr("Edited cells"));
  cells->setObjectName(QStringLiteral("editShowCells"));
  cells->setToolTip(tr("Show the cells the edits changed (yellow)"));
  cells->setCheckable(true);
  cells->setChecked(overlay->showEditedCells());
  connect(cells, &QAction::toggled, overlay, &widgets::EditOverlay::setShowEditedCells);
  QAction* raw = bar->addAction(tr("Clear edits"));
  raw->setObjectName(QStringLiteral("editClear"));
  raw->setToolTip(tr("Back to the raw map (undoable)"));
  connect(raw, &QAction::triggered, this, [this] { setMapEdits(edit::MapEdits{}); });

  connect(overlay, &widgets::EditOverlay::editFinished, this, [this](const edit::MapEdit& e) {
    edit::MapEdits after = edits_;
    if (Status s = after.push(e); !s) {
      statusBar()->showMessage(tr("Edit rejected: %1").arg(QString::fromStdString(s.error())),
                               10000);
      return;
    }
    measure_panel_->undoStack()->push(new EditCommand(this, edits_, after, editText(e)));
  });
}

void MainWindow::applyMapEdits(const edit::MapEdits& edits) {
  edits_ = edits;
  auto shared = std::make_shared<const edit::MapEdits>(edits_);
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker_, [worker, shared] { worker->setEdits(shared); }, Qt::QueuedConnection);
}

void MainWindow::setMapEdits(const edit::MapEdits& edits) {
  if (edits == edits_) return;
  measure_panel_->undoStack()->push(new EditCommand(this, edits_, edits, tr("Map edits")));
}

bool MainWindow::saveEditsTo(const QString& path) {
  const Status s = edit::saveEdits(edits_, path.toStdString());
  finishExport(tr("map edits"), path, s ? QString() : QString::fromStdString(s.error()));
  return s.ok();
}

bool MainWindow::openEditsFrom(const QString& path) {
  auto e = edit::loadEdits(path.toStdString());
  if (!e) {
    postMessage(MessageSeverity::kError, tr("Map edits"), QString::fromStdString(e.error()),
                tr("Check the file: each edit names its kind and points."));
    return false;
  }
  setMapEdits(*e);
  return true;
}

void MainWindow::exportNavigationSetTo(const QString& yaml_path) {
  const QString what = tr("navigation set");
  const std::shared_ptr<const session::Snapshot> snap = lastSnapshot();
  std::shared_ptr<const edit::EditedMap> edited = snap ? snap->edits : nullptr;
  if (!edited) {
    const std::shared_ptr<const session::MapImage> map = map_view_->map();
    if (!map) {
      finishExport(what, yaml_path, tr("there is no map yet: connect a source or open a recording"));
      return;
    }
    // No edits: the map as it is, cropped as Save Map crops it, with empty masks.
    auto e = edit::applyEdits(session::cropToKnown(*map, session::kSavedMapMargin), {});
    if (!e) {
      finishExport(what, yaml_path, QString::fromStdString(e.error()));
      return;
    }
    edited = std::make_shared<const edit::EditedMap>(std::move(e).value());
  }
  const std::string path = yaml_path.toStdString();
  const edit::MapEdits edits = edits_;
  ExportTask::run(
      this, what,
      [edited, edits, path](const ProgressCallback& progress) {
        auto r = edit::exportNavigationSet(*edited, path, {}, progress);
        if (!r) return Status::failure(r.error());
        // The edits beside the set, so that they can be opened again and re-applied.
        return edit::saveEdits(edits, edit::editsPathFor(path));
      },
      [this, what, yaml_path](const QString& error, bool) { finishExport(what, yaml_path, error); });
}

void MainWindow::createEditFileActions(QMenu* file, QMenu* exp) {
  QAction* nav = exp->addAction(tr("Navigation Map Set\u2026"));
  nav->setObjectName(QStringLiteral("exportNavigationSet"));
  nav->setToolTip(tr("The edited map, the Nav2 keepout and speed masks (same cells) and their "
                     "filter-info YAML"));
  connect(nav, &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export Navigation Map Set"), exportDirectory() + QStringLiteral("/map.yaml"),
        tr("Map YAML (*.yaml)"));
    if (!path.isEmpty()) exportNavigationSetTo(path);
  });
  QAction* save = file->addAction(tr("Save Map &Edits\u2026"));
  save->setObjectName(QStringLiteral("saveEdits"));
  connect(save, &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Save Map Edits"), exportDirectory() + QStringLiteral("/map.edits.yaml"),
        tr("Map edits (*.yaml)"));
    if (!path.isEmpty()) saveEditsTo(path);
  });
  QAction* open = file->addAction(tr("Open Map Ed&its\u2026"));
  open->setObjectName(QStringLiteral("openEdits"));
  connect(open, &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open Map Edits"), exportDirectory(),
                                                      tr("Map edits (*.yaml)"));
    if (!path.isEmpty()) openEditsFrom(path);
  });
}

}  // namespace lidarmap::app
