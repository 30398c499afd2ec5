#include "point_cloud_view.h"

#include <QElapsedTimer>
#include <QEvent>
#include <QLabel>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>

// VTK: only in this file.
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

namespace lidarmap::widgets {

namespace {

constexpr const char* kArrayNames[] = {"height", "time", "intensity"};

int index(CloudColor m) { return static_cast<int>(m); }

}  // namespace

struct PointCloudView::Vtk {
  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkFloatArray> arrays[3];
  vtkNew<vtkLookupTable> lut;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  vtkNew<vtkScalarBarActor> legend;
};

PointCloudView::PointCloudView(QWidget* parent) : QWidget(parent) {
  layout_ = new QVBoxLayout(this);
  layout_->setContentsMargins(0, 0, 0, 0);
  placeholder_ = new QLabel(tr("No point cloud yet \u2014 map a recording or a live source"), this);
  placeholder_->setAlignment(Qt::AlignCenter);
  placeholder_->setWordWrap(true);
  layout_->addWidget(placeholder_);
  timer_ = new QTimer(this);
  timer_->setSingleShot(true);
  timer_->setInterval(kUpdateInterval);
  connect(timer_, &QTimer::timeout, this, &PointCloudView::applyCloud);
  setMinimumSize(200, 150);
}

PointCloudView::~PointCloudView() = default;

bool PointCloudView::hasRenderer() const { return vtk_ != nullptr; }

void PointCloudView::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  // Deferred: a tabbed dock is shown for a moment while the main window lays its docks out.
  QTimer::singleShot(0, this, &PointCloudView::activateIfSeen);
}

void PointCloudView::activateIfSeen() {
  // A dock behind another tab stays "visible" to Qt, with nothing of it on screen.
  if (!isVisible() || visibleRegion().isEmpty()) return;
  ensureVtk();
  if (pending_ != shown_cloud_ && !timer_->isActive()) timer_->start(0);
}

void PointCloudView::ensureVtk() {
  if (vtk_) return;
  vtk_ = std::make_unique<Vtk>();
  Vtk& v = *vtk_;
  v.widget = new QVTKOpenGLNativeWidget(this);
  v.widget->setObjectName(QStringLiteral("pointCloudVtkWidget"));
  v.widget->setFormat(QVTKOpenGLNativeWidget::defaultFormat());
  v.widget->setRenderWindow(v.window);
  v.window->AddRenderer(v.renderer);
  v.renderer->SetBackground(0.11, 0.12, 0.14);
  v.renderer->SetBackground2(0.20, 0.22, 0.26);
  v.renderer->GradientBackgroundOn();

  v.points->SetDataTypeToFloat();
  v.data->SetPoints(v.points);
  v.data->SetVerts(v.verts);
  for (int k = 0; k < 3; ++k) {
    v.arrays[k]->SetName(kArrayNames[k]);
    v.data->GetPointData()->AddArray(v.arrays[k]);
  }
  v.lut->SetHueRange(0.667, 0.0);  // blue (low) to red (high)
  v.lut->SetNumberOfTableValues(256);
  v.lut->Build();
  v.mapper->SetInputData(v.data);
  v.mapper->SetLookupTable(v.lut);
  v.mapper->SetScalarModeToUsePointFieldData();
  v.mapper->ScalarVisibilityOn();
  v.actor->SetMapper(v.mapper);
  v.actor->GetProperty()->SetPointSize(2.0);
  v.renderer->AddActor(v.actor);

  v.legend->SetLookupTable(v.lut);
  // Along the bottom: docks are usually taller than wide, and it stays clear of the cloud.
  v.legend->SetOrientationToHorizontal();
  v.legend->SetTextPositionToPrecedeScalarBar();  // the labels under the bar, the title over it
  v.legend->SetNumberOfLabels(5);
  v.legend->SetMaximumHeightInPixels(80);
  v.legend->SetBarRatio(0.3);
  v.legend->SetPosition(0.08, 0.01);
  v.legend->SetPosition2(0.84, 0.14);
  v.legend->UnconstrainedFontSizeOn();
  v.legend->GetTitleTextProperty()->SetFontSize(14);
  v.legend->GetTitleTextProperty()->SetBold(true);
  v.legend->GetTitleTextProperty()->SetItalic(false);
  v.legend->GetLabelTextProperty()->SetFontSize(12);
  v.legend->GetLabelTextProperty()->SetItalic(false);
  v.legend->SetLabelFormat("%.4g");
  v.legend->SetVisibility(false);
  v.renderer->AddViewProp(v.legend);

  v.widget->installEventFilter(this);
  layout_->addWidget(v.widget, 1);
  placeholder_->setVisible(false);
  applyColor();
}

void PointCloudView::setCloud(std::shared_ptr<const PointCloud> cloud) {
  pending_ = std::move(cloud);
  // Coalesce: the first cloud after a quiet spell waits one interval, later ones join it.
  if (vtk_ && !timer_->isActive() && isVisible()) timer_->start();
}

void PointCloudView::applyCloud() {
  if (!vtk_ || pending_ == shown_cloud_) return;
  QElapsedTimer took;
  took.start();
  Vtk& v = *vtk_;
  const std::shared_ptr<const PointCloud> cloud = pending_;
  const bool restart =
      !cloud || !shown_cloud_ || cloud->epoch != shown_epoch_ || cloud->size() < shown_;
  if (restart) {
    v.points->Reset();
    v.verts->Reset();
    for (auto& a : v.arrays) a->Reset();
    shown_ = 0;
    for (auto& r : range_) r = {0, 0};
  }
  shown_cloud_ = cloud;
  shown_epoch_ = cloud ? cloud->epoch : 0;
  if (cloud && cloud->size() > shown_) {
    const std::size_t n = cloud->size();
    const std::size_t first = shown_;
    v.points->Resize(static_cast<vtkIdType>(n));
    for (auto& a : v.arrays) a->Resize(static_cast<vtkIdType>(n));
    cloud->forEachSpan(first, [&](const CloudPoint* p, std::size_t count) {
      for (std::size_t i = 0; i < count; ++i) {
        const CloudPoint& q = p[i];
        const vtkIdType id = v.points->InsertNextPoint(q.x, q.y, q.z);
        v.verts->InsertNextCell(1, &id);
        v.arrays[0]->InsertNextValue(q.z);
        v.arrays[1]->InsertNextValue(q.time);
        v.arrays[2]->InsertNextValue(q.intensity);
        const float val[3] = {q.z, q.time, q.intensity};
        for (int k = 0; k < 3; ++k) {
          if (shown_ == 0 && i == 0 && first == 0) {
            range_[k] = {val[k], val[k]};
          } else {
            range_[k][0] = std::min(range_[k][0], val[k]);
            range_[k][1] = std::max(range_[k][1], val[k]);
          }
        }
      }
    });
    shown_ = n;
  }
  v.points->Modified();
  v.verts->Modified();
  for (auto& a : v.arrays) a->Modified();
  v.data->Modified();
  ++updates_;
  applyColor();
  if (!user_camera_ && shown_ > 0) {
    fitCamera();  // renders
  } else {
    render();
  }
  const double ms = took.nsecsElapsed() / 1e6;
  max_update_ms_ = std::max(max_update_ms_, ms);
  // A huge cloud on a slow OpenGL (llvmpipe takes seconds for millions of points): stretch the
  // interval to 4x the last update, so that the view never takes more than a fifth of the GUI
  // thread while the cloud grows.
  timer_->setInterval(std::max(kUpdateInterval, static_cast<int>(4.0 * ms)));
  emit cloudShown(shown_);
  // A newer cloud came while this one was drawn: take it after one more interval.
  if (pending_ != shown_cloud_ && !timer_->isActive()) timer_->start();
}

std::array<double, 2> PointCloudView::colorRange() const {
  const auto& r = range_[index(mode_)];
  double lo = r[0], hi = r[1];
  if (hi - lo < 1e-6) hi = lo + 1.0;  // a flat cloud: one colour, still a readable scale
  return {lo, hi};
}

QString PointCloudView::legendTitle() const {
  switch (mode_) {
    case CloudColor::kHeight:
      return tr("height (m)");
    case CloudColor::kTime:
      return tr("time (s)");
    case CloudColor::kIntensity:
      return tr("RSSI");
  }
  return {};
}

void PointCloudView::setColorMode(CloudColor mode) {
  if (mode == mode_) return;
  mode_ = mode;
  if (!vtk_) return;
  applyColor();
  render();
}

void PointCloudView::applyColor() {
  if (!vtk_) return;
  Vtk& v = *vtk_;
  const auto range = colorRange();
  v.mapper->SelectColorArray(kArrayNames[index(mode_)]);
  v.mapper->SetScalarRange(range[0], range[1]);
  v.lut->SetTableRange(range[0], range[1]);
  v.legend->SetTitle(legendTitle().toUtf8().constData());
  v.legend->SetVisibility(shown_ > 0);
}

bool PointCloudView::eventFilter(QObject* watched, QEvent* event) {
  if (vtk_ && watched == vtk_->widget &&
      (event->type() == QEvent::MouseButtonPress || event->type() == QEvent::Wheel))
    user_camera_ = true;  // the user moves the camera: stop following the cloud
  return QWidget::eventFilter(watched, event);
}

void PointCloudView::resetCamera() {
  user_camera_ = false;
  fitCamera();
}

void PointCloudView::fitCamera() {
  if (!vtk_) return;
  Vtk& v = *vtk_;
  vtkCamera* cam = v.renderer->GetActiveCamera();
  // Oblique: from the south-west (-x, -y) and above, z up.
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(-1, -1.6, 1.4);
  cam->SetViewUp(0, 0, 1);
  v.renderer->ResetCamera();
  // ResetCamera fits the cloud's bounding sphere into the vertical view angle: the box fills
  // more than the sphere (zoom in a little), and a view narrower than tall sees less across.
  const int* size = v.window->GetSize();
  const double aspect = size[1] > 0 ? double(size[0]) / size[1] : 1.0;
  cam->Zoom(1.15 * std::min(1.0, aspect));
  render();
}

void PointCloudView::render() {
  if (!vtk_ || !vtk_->widget->isVisible()) return;
  vtk_->window->Render();
}

std::array<double, 6> PointCloudView::shownBounds() const {
  if (!vtk_ || shown_ == 0) return {0, 0, 0, 0, 0, 0};
  double b[6];
  vtk_->points->GetBounds(b);
  return {b[0], b[1], b[2], b[3], b[4], b[5]};
}

QImage PointCloudView::renderImage() {
  if (!vtk_) return {};
  return vtk_->widget->grabFramebuffer();
}

}  // namespace lidarmap::widgets
