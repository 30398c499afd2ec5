#include "map_view.h"

#include <QElapsedTimer>
#include <QFontMetricsF>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QRadialGradient>
#include <QResizeEvent>
#include <QTimer>
#include <QVector>
#include <QWheelEvent>
#include <algorithm>
#include <array>
#include <cmath>

#include "edit_overlay.h"
#include "measure_overlay.h"
#include "scale_bar.h"

namespace lidarmap::widgets {

namespace {

constexpr double kMinScale = 0.2;     // px/m: 1 km in 200 px
constexpr double kMaxScale = 4000.0;  // px/m: a 5 cm cell is 200 px
constexpr double kFitMargin = 1.12;   // a fit leaves 12 % around the content
constexpr int kCoarsestSide = 256;    // the pyramid ends at a level this small
// A level conversion that took longer than this (ms) makes the next new revision wait
// kConversionSpacing times as long (drawing the older one meanwhile): on a large map, converting
// every revision would take most of the GUI thread's time.
constexpr qint64 kSlowConversionMs = 8;
constexpr qint64 kConversionSpacing = 3;
// Smallest world box a fit shows (m): a fresh map is not blown up to fill the screen.
constexpr double kMinFitExtent = 6.0;

// The map's colours: map_server's image grey levels (254 free, 0 occupied, 205 unknown) toned
// so that they sit well in the dark window. Occupancy below 50 % (free-leaning) is shaded from
// kFree to kFreeish, above 50 % from kOccupiedish to kOccupied: a cell seen free once already
// reads lighter than unknown space, a cell seen occupied once darker.
const QColor kFree(0xf2, 0xf3, 0xf0);
const QColor kFreeish(0xc2, 0xc6, 0xc9);
const QColor kOccupiedish(0x6a, 0x70, 0x77);
const QColor kOccupied(0x1c, 0x20, 0x26);
const QColor kUnknown(0x8a, 0x90, 0x98);

const QColor kBackgroundCentre(0x1d, 0x22, 0x2a);
const QColor kBackgroundEdge(0x12, 0x15, 0x1a);
const QColor kMapEdge(0x00, 0x00, 0x00, 90);
const QColor kGrid(0x4a, 0x8f, 0xd8, 60);
const QColor kGridLabel(0x9a, 0xa5, 0xb4);
const QColor kPath(0x1e, 0x88, 0xe5);
const QColor kPathStart(0x2e, 0xb8, 0x6e);
const QColor kRobot(0xff, 0x8a, 0x1e);
const QColor kAxisX(0xe0, 0x40, 0x40);
const QColor kAxisY(0x30, 0xb0, 0x50);
const QColor kText(0xd4, 0xda, 0xe3);
const QColor kTextDim(0x8d, 0x97, 0xa5);
const QColor kPanel(0x0b, 0x0d, 0x11, 200);

// A coordinate with a real minus sign (U+2212).
QString coordinate(double v, int decimals) {
  const QString s = QString::number(std::abs(v), 'f', decimals);
  return (v < 0 && s != QString::number(0.0, 'f', decimals) ? QStringLiteral("\u2212")
                                                            : QString()) +
         s;
}

void drawPanel(QPainter& p, const QRectF& r) { paintPanel(p, r, kPanel); }

// The colour of every int8 cell value, indexed by the value as uint8 (-1 -> 255).
const std::array<QRgb, 256>& colourTable() {
  static const std::array<QRgb, 256> table = [] {
    std::array<QRgb, 256> t{};
    t.fill(kUnknown.rgb());
    const auto mix = [](const QColor& a, const QColor& b, double f) {
      const auto c = [f](int x, int y) { return static_cast<int>(std::lround(x + (y - x) * f)); };
      return qRgb(c(a.red(), b.red()), c(a.green(), b.green()), c(a.blue(), b.blue()));
    };
    for (int v = 0; v <= 100; ++v) {
      t[static_cast<std::size_t>(v)] =
          v <= 50 ? mix(kFree, kFreeish, v / 50.0) : mix(kOccupiedish, kOccupied, (v - 50) / 50.0);
    }
    return t;
  }();
  return table;
}

// How many pyramid levels a grid of w x h cells has: level k has ceil(w / 2^k) x ceil(h / 2^k)
// pixels, and the last one is the first that fits in kCoarsestSide.
int levelCount(int w, int h) {
  int n = 1;
  while (std::max(w, h) > kCoarsestSide) {
    w = (w + 1) / 2;
    h = (h + 1) / 2;
    ++n;
  }
  return n;
}

// The image of one pyramid level, straight from the cells (rows from the bottom) into an image
// (rows from the top): each pixel shows the highest value of the `factor` x `factor` cells it
// covers (clipped at the grid's edge), so an occupied or lethal cell survives zooming out, a known
// cell beats unknown (-1), and unknown stays only where all are. `key` maps a cell value to the
// value compared (and looked up in `table`). One pass over the cells whatever the factor, and an
// image only as large as the level: no full-resolution image is made to be shrunk.
template <typename Cell, typename Key>
QImage levelImage(const Cell* cells, int width, int height, int factor,
                  const std::array<QRgb, 256>& table, QImage::Format format, Key key) {
  const int ow = (width + factor - 1) / factor, oh = (height + factor - 1) / factor;
  QImage image(ow, oh, format);
  if (image.isNull()) return image;
  std::vector<uint8_t> row_max(static_cast<std::size_t>(width));
  for (int oy = 0; oy < oh; ++oy) {
    // Image row oy covers grid rows from the top: height-1-oy*factor down to ... (clipped).
    const int top = height - 1 - oy * factor;
    const int bottom = std::max(0, top - factor + 1);
    const Cell* src = cells + static_cast<std::size_t>(top) * width;
    for (int x = 0; x < width; ++x) row_max[x] = key(src[x]);
    for (int y = top - 1; y >= bottom; --y) {
      src = cells + static_cast<std::size_t>(y) * width;
      for (int x = 0; x < width; ++x) row_max[x] = std::max(row_max[x], key(src[x]));
    }
    auto* dst = reinterpret_cast<QRgb*>(image.scanLine(oy));
    if (factor == 1) {
      for (int x = 0; x < width; ++x) dst[x] = table[row_max[x]];
      continue;
    }
    for (int ox = 0; ox < ow; ++ox) {
      const int x0 = ox * factor, x1 = std::min(width, x0 + factor);
      uint8_t m = row_max[x0];
      for (int x = x0 + 1; x < x1; ++x) m = std::max(m, row_max[x]);
      dst[ox] = table[m];
    }
  }
  return image;
}

// RViz's "costmap" colour scheme, premultiplied for Format_ARGB32_Premultiplied: free and
// unknown transparent (the map shows through), 1..252 from blue (far) to red (near), inscribed
// cyan, lethal magenta.
const std::array<QRgb, 256>& costTable() {
  static const std::array<QRgb, 256> table = [] {
    std::array<QRgb, 256> t{};
    t.fill(qRgba(0, 0, 0, 0));
    const auto pre = [](int r, int g, int b, int a) {
      return qRgba(r * a / 255, g * a / 255, b * a / 255, a);
    };
    for (int c = 1; c <= 252; ++c) {
      const double f = (c - 1) / 251.0;  // 0 far .. 1 next to the inscribed radius
      const int r = static_cast<int>(std::lround(255.0 * f));
      const int b = static_cast<int>(std::lround(255.0 * (1.0 - f)));
      const int g = static_cast<int>(std::lround(90.0 * (1.0 - std::abs(2.0 * f - 1.0))));
      t[static_cast<std::size_t>(c)] = pre(r, g, b, static_cast<int>(std::lround(90 + 100 * f)));
    }
    t[253] = pre(0x00, 0xe5, 0xff, 150);  // inscribed: cyan
    t[254] = pre(0xff, 0x00, 0xff, 235);  // lethal: magenta
    return t;
  }();
  return table;
}

// colourTable() indexed by cell value + 1 (0 unknown, 1..101 occupancy 0..100 %), so that the
// order of the keys is that of the values.
const std::array<QRgb, 256>& shiftedColourTable() {
  static const std::array<QRgb, 256> table = [] {
    std::array<QRgb, 256> t{};
    for (int k = 0; k < 256; ++k)
      t[static_cast<std::size_t>(k)] =
          colourTable()[static_cast<uint8_t>(static_cast<int8_t>(std::min(k - 1, 127)))];
    return t;
  }();
  return table;
}

uint8_t cellKey(int8_t v) { return static_cast<uint8_t>(std::clamp<int>(v, -1, 100) + 1); }

// Unknown (255) is transparent like free space: it must not win over lethal when pooled.
uint8_t costKey(uint8_t c) { return c == 255 ? 0 : c; }

const QColor kFootprint(0x3d, 0xf5, 0x8c);
const QColor kObjectStatic(0x5c, 0xe1, 0xe6);
const QColor kObjectMoving(0xff, 0xd2, 0x3f);

}  // namespace

MapView::MapView(QWidget* parent) : QWidget(parent), view_(kMinScale, kMaxScale) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setCursor(Qt::CrossCursor);
  placeholder_ = tr("No map yet \u2014 connect a source or open a recording");
  measure_ = new MeasureOverlay(this);
  edit_ = new EditOverlay(this);
  // One tool at a time: a measuring tool ends the edit tool.
  connect(measure_, &MeasureOverlay::toolChanged, this, [this](MeasureTool t) {
    if (t != MeasureTool::kNone) edit_->setTool(EditTool::kNone);
  });
  conversion_clock_.start();
  conversion_timer_ = new QTimer(this);
  conversion_timer_->setSingleShot(true);
  connect(conversion_timer_, &QTimer::timeout, this, [this] { update(); });
}

bool MapView::conversionDue() {
  const qint64 wait = convert_after_ms_ - conversion_clock_.elapsed();
  if (wait <= 0) return true;
  if (!conversion_timer_->isActive()) conversion_timer_->start(static_cast<int>(wait) + 1);
  return false;
}

void MapView::noteConversion(qint64 took_ms) {
  if (took_ms >= kSlowConversionMs)
    convert_after_ms_ = conversion_clock_.elapsed() + kConversionSpacing * took_ms;
}

QRgb MapView::cellColour(int value) {
  return colourTable()[static_cast<uint8_t>(static_cast<int8_t>(std::clamp(value, -128, 127)))];
}

void MapView::setMap(std::shared_ptr<const session::MapImage> map) {
  if (map == map_) return;
  if (!map) {
    map_.reset();
    imaged_.reset();
    levels_.clear();
    fitted_ = false;
    update();
    return;
  }
  map_ = std::move(map);
  autoFitIfNeeded();
  update();
}

QRgb MapView::costColour(uint8_t cost) { return costTable()[cost]; }

void MapView::setCostmap(std::shared_ptr<const session::CostmapImages> costmap) {
  if (costmap == costmap_) return;
  costmap_ = std::move(costmap);
  update();
}

void MapView::setCostLayerVisible(session::CostLayer layer, bool on) {
  CostOverlay& o = layers_[static_cast<std::size_t>(layer)];
  if (o.visible == on) return;
  o.visible = on;
  if (!on) {  // a hidden layer keeps no image
    o.imaged.reset();
    o.levels.clear();
  }
  update();
}

void MapView::setFootprint(std::shared_ptr<const std::vector<costmap::Point2D>> footprint) {
  if (footprint == footprint_) return;
  footprint_ = std::move(footprint);
  update();
}

void MapView::setShowFootprint(bool on) {
  show_footprint_ = on;
  update();
}

void MapView::setObjects(std::shared_ptr<const std::vector<session::SeenObject>> objects) {
  if (objects == objects_) return;
  objects_ = std::move(objects);
  update();
}

void MapView::setShowObjects(bool on) {
  show_objects_ = on;
  update();
}

void MapView::setPose(const Pose2D& pose) {
  pose_ = pose;
  has_pose_ = true;
  autoFitIfNeeded();
  update();
}

void MapView::clearPose() {
  if (!has_pose_) return;
  has_pose_ = false;
  update();
}

void MapView::setTrajectory(std::shared_ptr<const std::vector<Pose2D>> trajectory) {
  if (trajectory == trajectory_) return;
  trajectory_ = std::move(trajectory);
  rebuildPath();
  update();
}

void MapView::setParticles(std::shared_ptr<const std::vector<Pose2D>> particles, int best) {
  if (particles == particles_ && best == best_particle_) return;
  particles_ = std::move(particles);
  best_particle_ = best;
  update();
}

void MapView::paintParticles(QPainter& p) const {
  if (!particles_ || particles_->empty()) return;
  // Small arrows in a colour the robot, the walls and the costmap do not use, with a dark rim;
  // the best particle in white.
  const QColor other(170, 255, 60), best(255, 255, 255), rim(0, 0, 0, 170);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < particles_->size(); ++k) {
      const Pose2D& q = (*particles_)[k];
      const bool is_best = static_cast<int>(k) == best_particle_;
      const QPointF o = toWidget(q.x, q.y);
      const double c = std::cos(q.theta), s = std::sin(q.theta);
      const QPointF tip = o + QPointF(11 * c, -11 * s);
      const QColor col = pass == 0 ? rim : (is_best ? best : other);
      p.setPen(QPen(col, pass == 0 ? 3.6 : 1.6, Qt::SolidLine, Qt::RoundCap));
      p.drawLine(o, tip);
      p.setBrush(col);
      p.drawEllipse(o, pass == 0 ? 3.2 : 2.2, pass == 0 ? 3.2 : 2.2);
    }
  }
  p.setBrush(Qt::NoBrush);
}

void MapView::clear() {
  particles_.reset();
  best_particle_ = -1;
  setMap(nullptr);
  costmap_.reset();
  for (CostOverlay& o : layers_) {
    o.imaged.reset();
    o.levels.clear();
  }
  footprint_.reset();
  objects_.reset();
  has_pose_ = false;
  trajectory_.reset();
  rebuildPath();
  view_.setAutoFit(true);
  fitted_ = false;
  update();
}

void MapView::setPlaceholderText(const QString& text) {
  if (text == placeholder_) return;
  placeholder_ = text;
  update();
}

void MapView::setBanner(const QString& text) {
  if (text == banner_) return;
  banner_ = text;
  update();
}

void MapView::setShowGrid(bool on) {
  show_grid_ = on;
  update();
}

void MapView::setShowPath(bool on) {
  show_path_ = on;
  update();
}

QPointF MapView::toWidget(double x, double y) const {
  return view_.toWidget(QPointF(x, y), size());
}

QPointF MapView::toWorld(const QPointF& w) const { return view_.toPlane(w, size()); }

QRectF MapView::visibleWorld() const {
  const QPointF a = toWorld(QPointF(0, 0));
  const QPointF b = toWorld(QPointF(width(), height()));
  return QRectF(QPointF(a.x(), b.y()), QPointF(b.x(), a.y()));  // y up: b is the bottom
}

// ---- content and fitting ----

void MapView::rebuildPath() {
  const std::size_t n = trajectory_ ? trajectory_->size() : 0;
  // A trajectory that extends the one the path was built from (the usual case: the mapper only
  // appends) is simplified from where the last one ended; anything else from the start.
  const bool extends = path_from_ > 0 && n >= path_from_ &&
                       (*trajectory_)[path_from_ - 1].x == path_last_.x() &&
                       (*trajectory_)[path_from_ - 1].y == path_last_.y();
  if (!extends) {
    path_.clear();
    path_run_.clear();
    path_from_ = 0;
  }
  for (std::size_t i = path_from_; i < n; ++i)
    addPathPoint(QPointF((*trajectory_)[i].x, (*trajectory_)[i].y));
  path_from_ = n;
  if (n > 0) path_last_ = QPointF(trajectory_->back().x, trajectory_->back().y);
}

void MapView::addPathPoint(const QPointF& q) {
  // Streaming simplification: the points after the last kept one (the run) are dropped as long
  // as they all lie within kPathTolerance of the straight line from it to the newest point; a
  // run is at most kMaxRun points long, so each point costs at most kMaxRun distance tests.
  constexpr double kPathTolerance = 0.01;  // m
  constexpr std::size_t kMaxRun = 64;
  if (path_.isEmpty()) {
    path_.push_back(q);
    return;
  }
  if (!path_run_.empty()) {
    const QPointF a = path_.back();
    const QPointF d = q - a;
    const double len = std::hypot(d.x(), d.y());
    bool straight = path_run_.size() < kMaxRun;
    for (std::size_t k = 0; straight && k < path_run_.size(); ++k) {
      const QPointF e = path_run_[k] - a;
      const double off =
          len > 1e-9 ? std::abs(d.x() * e.y() - d.y() * e.x()) / len : std::hypot(e.x(), e.y());
      straight = off <= kPathTolerance;
    }
    if (!straight) {
      path_.push_back(path_run_.back());  // the run's end becomes the next kept point
      path_run_.clear();
    }
  }
  path_run_.push_back(q);
}

QRectF MapView::contentBox() const {
  QRectF box;
  if (map_ && !map_->known.empty()) {
    const double r = map_->resolution;
    box = QRectF(
        QPointF(map_->origin_x + map_->known.min_x * r, map_->origin_y + map_->known.min_y * r),
        QPointF(map_->origin_x + (map_->known.max_x + 1) * r,
                map_->origin_y + (map_->known.max_y + 1) * r));
  }
  if (has_pose_) {
    const QRectF robot(pose_.x - 0.5, pose_.y - 0.5, 1.0, 1.0);
    box = box.isNull() ? robot : box.united(robot);
  }
  return box;
}

void MapView::autoFitIfNeeded() {
  if (!view_.autoFit()) return;
  const QRectF box = contentBox();
  if (box.isNull()) return;
  if (!fitted_) {
    applyFit();
    return;
  }
  // Refit when the content leaves the view (less a small border) or fills well under half of it.
  const QRectF view = visibleWorld();
  const double border = 12.0 / view_.scale();
  const QRectF inner = view.adjusted(border, border, -border, -border);
  const bool outside = !inner.contains(box);
  const bool small = box.width() < 0.45 * view.width() && box.height() < 0.45 * view.height() &&
                     std::max(box.width(), box.height()) * kFitMargin > kMinFitExtent;
  if (outside || small) applyFit();
}

void MapView::applyFit() {
  const QRectF box = contentBox();
  if (box.isNull()) {
    view_.setView(std::min(width(), height()) / (2.0 * kMinFitExtent), QPointF());
    return;
  }
  const QSizeF extent(std::max(box.width() * kFitMargin, kMinFitExtent),
                      std::max(box.height() * kFitMargin, kMinFitExtent));
  const QSizeF room(std::max(40.0, width() - 16.0), std::max(40.0, height() - 16.0));
  view_.setView(view_.fitScale(extent, room), box.center());
  fitted_ = true;
}

void MapView::fit() {
  view_.setAutoFit(true);
  applyFit();
  update();
  emit viewChanged();
}

void MapView::zoomIn() {
  using V = ViewTransform;
  zoomAbout(QPointF(width() / 2.0, height() / 2.0), V::kWheelStep * V::kWheelStep);
}

void MapView::zoomOut() {
  using V = ViewTransform;
  zoomAbout(QPointF(width() / 2.0, height() / 2.0), 1.0 / (V::kWheelStep * V::kWheelStep));
}

void MapView::zoomAbout(const QPointF& pos, double factor) {
  if (!view_.zoomAbout(pos, factor, size())) return;
  update();
  emit viewChanged();
}

// ---- events ----

void MapView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (view_.autoFit()) applyFit();
}

void MapView::wheelEvent(QWheelEvent* event) {
  zoomAbout(event->position(), ViewTransform::wheelFactor(event->angleDelta().y()));
  event->accept();
}

void MapView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    press_pos_ = event->localPos();
    press_moved_ = false;
  }
  if (event->button() == Qt::RightButton && (edit_->finish() || measure_->finish())) {
    event->accept();
    return;
  }
  if (ViewTransform::isPanButton(event->button())) {
    view_.beginDrag(event->localPos());
    setCursor(Qt::ClosedHandCursor);
    event->accept();
    return;
  }
  QWidget::mousePressEvent(event);
}

void MapView::mouseMoveEvent(QMouseEvent* event) {
  hovering_ = true;
  hover_pos_ = event->localPos();
  measure_->hover(hover_pos_, true);
  edit_->hover(hover_pos_, true);
  const QPointF from_press = event->localPos() - press_pos_;
  if (std::abs(from_press.x()) + std::abs(from_press.y()) > 4.0) press_moved_ = true;
  if (view_.dragTo(event->localPos())) emit viewChanged();
  emit cursorMoved(toWorld(hover_pos_));
  update();
}

void MapView::mouseReleaseEvent(QMouseEvent* event) {
  if (view_.dragging() && ViewTransform::isPanButton(event->button())) {
    view_.endDrag();
    setCursor(Qt::CrossCursor);
    if (event->button() == Qt::LeftButton && !press_moved_ && !edit_->click(event->localPos()))
      measure_->click(event->localPos());
    event->accept();
    return;
  }
  QWidget::mouseReleaseEvent(event);
}

void MapView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && edit_->active()) {
    edit_->click(event->localPos());
    edit_->finish();
    event->accept();
    return;
  }
  if (event->button() == Qt::LeftButton && measure_->active()) {
    // The second press of a double click: a point like any click (the same spot adds none),
    // and a polyline ends with it.
    measure_->click(event->localPos());
    measure_->finish();
    event->accept();
    return;
  }
  if (event->button() == Qt::LeftButton) {
    fit();
    event->accept();
    return;
  }
  QWidget::mouseDoubleClickEvent(event);
}

void MapView::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Escape && (edit_->cancel() || measure_->cancel())) {
    event->accept();
    return;
  }
  if ((event->key() == Qt::Key_Return || event->key() == Qt::Key_Enter) &&
      (edit_->finish() || measure_->finish())) {
    event->accept();
    return;
  }
  QWidget::keyPressEvent(event);
}

void MapView::leaveEvent(QEvent* event) {
  hovering_ = false;
  measure_->hover(hover_pos_, false);
  edit_->hover(hover_pos_, false);
  update();
  QWidget::leaveEvent(event);
}

// ---- painting ----

void MapView::rebuildImages() {
  if (map_ == imaged_) return;
  levels_.clear();
  imaged_ = map_;
  imaged_built_ = false;
  if (!map_ || map_->width <= 0 || map_->height <= 0 ||
      map_->cells.size() != static_cast<std::size_t>(map_->width) * map_->height)
    return;
  const int n = levelCount(map_->width, map_->height);
  for (int k = 0, factor = 1; k < n; ++k, factor *= 2) levels_.push_back({QImage(), factor});
}

const QImage& MapView::mapLevel(std::size_t k) {
  Level& level = levels_[k];
  if (level.image.isNull()) {
    QElapsedTimer t;
    t.start();
    level.image = levelImage(imaged_->cells.data(), imaged_->width, imaged_->height, level.cells,
                             shiftedColourTable(), QImage::Format_RGB32, cellKey);
    noteConversion(t.elapsed());
    if (!imaged_built_) ++image_builds_;
    imaged_built_ = true;
  }
  return level.image;
}

void MapView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setRenderHint(QPainter::TextAntialiasing, true);
  paintBackground(p);
  paintMap(p);
  paintCostLayers(p);
  if (show_grid_) paintGrid(p);
  paintOriginAxes(p);
  if (show_path_) paintPath(p);
  if (show_objects_) paintObjects(p);
  if (show_footprint_) paintFootprint(p);
  if (has_pose_) paintRobot(p);
  paintParticles(p);  // over the robot, which they surround
  edit_->paint(p);
  measure_->paint(p);
  paintOverlay(p);
}

void MapView::paintBackground(QPainter& p) {
  // A radial gradient costs a computation per pixel: render it once per widget size.
  const QSize size = this->size() * devicePixelRatioF();
  if (background_.size() != size) {
    background_ = QImage(size, QImage::Format_RGB32);
    background_.setDevicePixelRatio(devicePixelRatioF());
    QPainter bp(&background_);
    const QPointF c(width() / 2.0, height() / 2.0);
    QRadialGradient g(c, std::hypot(width(), height()) / 2.0);
    g.setColorAt(0.0, kBackgroundCentre);
    g.setColorAt(1.0, kBackgroundEdge);
    bp.fillRect(rect(), g);
  }
  p.drawImage(QPointF(0, 0), background_);
}

void MapView::paintMap(QPainter& p) {
  if (map_ != imaged_) {
    // A newer revision: converted now, unless a conversion was slow a moment ago and the older
    // revision can still be drawn at this zoom (then it shows until the conversion is due).
    bool can_wait = map_ && imaged_ && !levels_.empty();
    if (can_wait) {
      std::size_t k = 0;
      const double scale = view_.scale();
      while (k + 1 < levels_.size() && levels_[k].cells * imaged_->resolution * scale < 1.0) ++k;
      can_wait = !levels_[k].image.isNull();
    }
    if (!can_wait || conversionDue()) rebuildImages();
  }
  if (!imaged_ || levels_.empty()) return;
  const session::MapImage& m = *imaged_;
  // The level whose pixels are at least one screen pixel (or the coarsest).
  const double cell_px = m.resolution * view_.scale();
  std::size_t k = 0;
  while (k + 1 < levels_.size() && levels_[k].cells * cell_px < 1.0) ++k;
  const Level& level = levels_[k];
  // Built at the first paint that needs it.
  const QImage& image = mapLevel(k);
  const double px_m = m.resolution * level.cells;  // metres per level pixel
  const int iw = image.width(), ih = image.height();
  const double top = m.origin_y + ih * px_m;  // world y of the image's top edge

  // The visible part of the image, in whole level pixels.
  const QRectF view = visibleWorld();
  const int x0 = std::max(0, static_cast<int>(std::floor((view.left() - m.origin_x) / px_m)));
  const int x1 = std::min(iw, static_cast<int>(std::ceil((view.right() - m.origin_x) / px_m)));
  const int y0 = std::max(0, static_cast<int>(std::floor((top - view.bottom()) / px_m)));
  const int y1 = std::min(ih, static_cast<int>(std::ceil((top - view.top()) / px_m)));
  if (x1 > x0 && y1 > y0) {
    const QPointF tl = toWidget(m.origin_x + x0 * px_m, top - y0 * px_m);
    const QPointF br = toWidget(m.origin_x + x1 * px_m, top - y1 * px_m);
    // Crisp cells when magnified; filtered only when the coarsest level is still shrunk.
    p.setRenderHint(QPainter::SmoothPixmapTransform, level.cells * cell_px < 1.0);
    p.drawImage(QRectF(tl, br), image, QRectF(x0, y0, x1 - x0, y1 - y0));
    p.setRenderHint(QPainter::SmoothPixmapTransform, false);
  }
  // The map's edge.
  const QPointF a = toWidget(m.origin_x, m.origin_y + m.heightMetres());
  const QPointF b = toWidget(m.origin_x + m.widthMetres(), m.origin_y);
  p.setPen(QPen(kMapEdge, 1.0));
  p.setBrush(Qt::NoBrush);
  p.drawRect(QRectF(a, b));
}

void MapView::paintCostLayers(QPainter& p) {
  const QRectF view = visibleWorld();
  for (std::size_t k = 0; k < layers_.size(); ++k) {
    CostOverlay& o = layers_[k];
    o.drawn = false;
    if (!o.visible || !costmap_) continue;
    const std::shared_ptr<const session::CostImage>& c = costmap_->layers[k];
    if (!c || c->width <= 0 || c->height <= 0 ||
        c->costs.size() != static_cast<std::size_t>(c->width) * c->height)
      continue;
    bool can_wait = c != o.imaged && o.imaged && !o.levels.empty();
    if (can_wait) {  // as for the map: the older costs may show a little longer
      std::size_t l = 0;
      while (l + 1 < o.levels.size() && (1 << l) * o.imaged->resolution * view_.scale() < 1.0) ++l;
      can_wait = !o.levels[l].isNull();
    }
    if (c != o.imaged && (!can_wait || conversionDue())) {
      o.imaged = c;
      o.levels.assign(static_cast<std::size_t>(levelCount(c->width, c->height)), QImage());
      o.built = false;
    }
    const session::CostImage& shown = *o.imaged;  // the costs drawn (maybe the older ones)
    // The level whose pixels are at least one screen pixel (or the coarsest), built at the first
    // paint that needs it; its pixels keep the highest cost they cover, so thin lethal lines stay.
    std::size_t level = 0;
    const double scale = view_.scale();
    while (level + 1 < o.levels.size() && (1 << level) * shown.resolution * scale < 1.0) ++level;
    const int factor = 1 << level;
    QImage& image = o.levels[level];
    if (image.isNull()) {
      QElapsedTimer t;
      t.start();
      image = levelImage(shown.costs.data(), shown.width, shown.height, factor, costTable(),
                         QImage::Format_ARGB32_Premultiplied, costKey);
      noteConversion(t.elapsed());
      if (!o.built) ++cost_image_builds_;
      o.built = true;
    }
    if (image.isNull()) continue;
    const double r = shown.resolution * factor;  // m per level pixel
    const int iw = image.width(), ih = image.height();
    const double top = shown.origin_y + ih * r;
    const int x0 = std::max(0, static_cast<int>(std::floor((view.left() - shown.origin_x) / r)));
    const int x1 = std::min(iw, static_cast<int>(std::ceil((view.right() - shown.origin_x) / r)));
    const int y0 = std::max(0, static_cast<int>(std::floor((top - view.bottom()) / r)));
    const int y1 = std::min(ih, static_cast<int>(std::ceil((top - view.top()) / r)));
    if (x1 <= x0 || y1 <= y0) continue;
    const QPointF tl = toWidget(shown.origin_x + x0 * r, top - y0 * r);
    const QPointF br = toWidget(shown.origin_x + x1 * r, top - y1 * r);
    // Filtered only when even the coarsest level is shrunk.
    p.setRenderHint(QPainter::SmoothPixmapTransform, r * view_.scale() < 1.0);
    p.drawImage(QRectF(tl, br), image, QRectF(x0, y0, x1 - x0, y1 - y0));
    p.setRenderHint(QPainter::SmoothPixmapTransform, false);
    o.drawn = true;
  }
}

void MapView::paintFootprint(QPainter& p) const {
  if (!footprint_ || footprint_->size() < 3) return;
  QPolygonF poly;
  for (const costmap::Point2D& q : *footprint_) poly << toWidget(q.x, q.y);
  QColor fill = kFootprint;
  fill.setAlpha(40);
  p.setBrush(fill);
  p.setPen(QPen(QColor(0, 0, 0, 150), 3.5, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.drawPolygon(poly);
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(kFootprint, 1.8, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.drawPolygon(poly);
}

void MapView::paintObjects(QPainter& p) const {
  if (!objects_ || objects_->empty()) return;
  QFont f = font();
  f.setPixelSize(10);
  p.setFont(f);
  const QFontMetricsF fm(f);
  const QRectF clip = QRectF(rect()).adjusted(-20, -20, 20, 20);
  // Labels only when there is room for them (not for a cloud of legs seen from far away).
  const bool labels = view_.scale() >= 40.0;
  for (const session::SeenObject& o : *objects_) {
    const QPointF c = toWidget(o.x, o.y);
    if (!clip.contains(c)) continue;
    // The object's true size, but never smaller than a few pixels.
    const double radius = std::max(o.diameter / 2.0 * view_.scale(), 4.0);
    const QColor colour = o.moving ? kObjectMoving : kObjectStatic;
    p.setPen(QPen(QColor(0, 0, 0, 160), o.moving ? 4.0 : 3.0));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(c, radius, radius);
    QColor fill = colour;
    fill.setAlpha(o.moving ? 110 : 40);
    p.setPen(QPen(colour, o.moving ? 2.2 : 1.4));
    p.setBrush(fill);
    p.drawEllipse(c, radius, radius);
    if (o.moving) {  // a halo that catches the eye
      p.setPen(QPen(colour, 1.0, Qt::DashLine));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(c, radius + 5, radius + 5);
    }
    if (!labels && !o.moving) continue;
    const QString text = QStringLiteral("%1 mm").arg(std::lround(o.diameter * 1000.0));
    const double tw = fm.horizontalAdvance(text);
    const QRectF box(c.x() + radius + 3, c.y() - fm.height() / 2 - 1, tw + 6, fm.height() + 2);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x0b, 0x0d, 0x11, 190));
    p.drawRoundedRect(box, 3, 3);
    p.setPen(colour);
    p.drawText(box, Qt::AlignCenter, text);
  }
}

void MapView::paintGrid(QPainter& p) const {
  const double step = ViewTransform::niceStep(70.0 / view_.scale());  // lines at least 70 px apart
  const QRectF view = visibleWorld();
  QPen pen(kGrid, 1.0);
  pen.setCosmetic(true);
  p.setPen(pen);
  QVector<QLineF> lines;
  const double gx0 = std::ceil(view.left() / step) * step;
  const double gy0 = std::ceil(view.top() / step) * step;
  for (double x = gx0; x <= view.right(); x += step)
    lines.push_back(QLineF(toWidget(x, view.top()), toWidget(x, view.bottom())));
  for (double y = gy0; y <= view.bottom(); y += step)
    lines.push_back(QLineF(toWidget(view.left(), y), toWidget(view.right(), y)));
  p.setRenderHint(QPainter::Antialiasing, false);
  p.drawLines(lines);
  p.setRenderHint(QPainter::Antialiasing, true);

  // Labels along the top (x) and the left (y) edges.
  QFont f = font();
  f.setPixelSize(10);
  p.setFont(f);
  const QFontMetricsF fm(f);
  const int decimals = step < 1.0 ? (step < 0.1 ? 2 : 1) : 0;
  const auto label = [&](const QPointF& at, const QString& text, bool centred) {
    const double tw = fm.horizontalAdvance(text);
    const QRectF box(centred ? at.x() - tw / 2 - 3 : at.x(), at.y(), tw + 6, fm.height());
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x12, 0x15, 0x1a, 170));
    p.drawRoundedRect(box, 3, 3);
    p.setPen(kGridLabel);
    p.drawText(box, Qt::AlignCenter, text);
  };
  for (double x = gx0; x <= view.right(); x += step) {
    const QPointF w = toWidget(x, 0);
    if (w.x() < 40 || w.x() > width() - 40) continue;
    label(QPointF(w.x(), 3), coordinate(std::abs(x) < step * 1e-6 ? 0.0 : x, decimals), true);
  }
  for (double y = gy0; y <= view.bottom(); y += step) {
    const QPointF w = toWidget(0, y);
    if (w.y() < 24 || w.y() > height() - 24) continue;
    label(QPointF(3, w.y() - fm.height() / 2),
          coordinate(std::abs(y) < step * 1e-6 ? 0.0 : y, decimals), false);
  }
}

void MapView::paintOriginAxes(QPainter& p) const {
  const QPointF o = toWidget(0, 0);
  if (!rect().adjusted(-40, -40, 40, 40).contains(o.toPoint())) return;
  const double len = std::clamp(0.5 * view_.scale(), 18.0, 42.0);  // half a metre, readable
  const auto arrow = [&](const QPointF& dir, const QColor& c) {
    const QPointF tip = o + dir * len;
    const QPointF n(-dir.y(), dir.x());
    p.setPen(QPen(c, 2.0, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(o, tip - dir * 5.0);
    QPainterPath head;
    head.moveTo(tip);
    head.lineTo(tip - dir * 7.0 + n * 3.5);
    head.lineTo(tip - dir * 7.0 - n * 3.5);
    head.closeSubpath();
    p.setPen(Qt::NoPen);
    p.setBrush(c);
    p.drawPath(head);
  };
  arrow(QPointF(1, 0), kAxisX);
  arrow(QPointF(0, -1), kAxisY);
}

void MapView::paintPath(QPainter& p) const {
  // The kept points and the newest one.
  const int count = path_.size() + (path_run_.empty() ? 0 : 1);
  if (count < 2) return;
  const auto point = [this](int i) {
    const QPointF& q = i < path_.size() ? path_[i] : path_run_.back();
    return toWidget(q.x(), q.y());
  };
  // Screen-space simplification and clipping, so that the cost follows what is visible, not the
  // length of the path: points closer than 1.5 px to the last drawn one are skipped, and the
  // path is cut into runs of segments that touch the view.
  const QRectF clip = QRectF(rect()).adjusted(-8, -8, 8, 8);
  std::vector<QPolygonF> runs;
  QPolygonF run;
  QPointF last = point(0);
  for (int i = 1; i < count; ++i) {
    const QPointF w = point(i);
    const bool end = i + 1 == count;
    if (!end && std::abs(w.x() - last.x()) + std::abs(w.y() - last.y()) < 1.5) continue;
    const QRectF box = QRectF(last, w).normalized().adjusted(-0.5, -0.5, 0.5, 0.5);
    if (box.intersects(clip)) {
      if (run.isEmpty()) run.push_back(last);
      run.push_back(w);
    } else if (!run.isEmpty()) {
      runs.push_back(std::move(run));
      run = QPolygonF();
    }
    last = w;
  }
  if (!run.isEmpty()) runs.push_back(std::move(run));

  const QPen halo(QColor(255, 255, 255, 110), 4.5, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);
  const QPen line(kPath, 2.2, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);
  p.setBrush(Qt::NoBrush);
  for (const QPen& pen : {halo, line}) {
    p.setPen(pen);
    for (const QPolygonF& r : runs) p.drawPolyline(r);
  }
  // Where the path began.
  const QPointF start = toWidget(path_.front().x(), path_.front().y());
  if (clip.contains(start)) {
    p.setPen(QPen(Qt::white, 1.5));
    p.setBrush(kPathStart);
    p.drawEllipse(start, 4.5, 4.5);
  }
}

void MapView::paintRobot(QPainter& p) const {
  const QPointF o = toWidget(pose_.x, pose_.y);
  // An arrow of constant size, pointing along the heading (screen y is down: angle negated).
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  const auto at = [&](double fx, double fy) {  // forward/left in px -> widget
    return o + QPointF(c * fx - s * fy, -(s * fx + c * fy));
  };
  QPainterPath arrow;
  arrow.moveTo(at(15, 0));
  arrow.lineTo(at(-9, 9.5));
  arrow.lineTo(at(-4, 0));
  arrow.lineTo(at(-9, -9.5));
  arrow.closeSubpath();
  p.setPen(QPen(QColor(0, 0, 0, 190), 2.0, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.setBrush(kRobot);
  p.drawPath(arrow);
}

void MapView::paintOverlay(QPainter& p) const {
  QFont f = font();
  f.setPixelSize(12);
  QFont bold = f;
  bold.setBold(true);
  const QFontMetricsF fm(f);
  const double pad = 8.0;
  const double line = fm.height() + 2.0;
  const double top_gap = show_grid_ ? 22.0 : pad;  // below the grid's x labels
  const double left_gap = show_grid_ ? 46.0 : pad;

  // Top left: what the map is.
  QStringList lines;
  QString title = tr("Map");
  if (map_) {
    const session::MapImage& m = *map_;
    lines << tr("%1 \u00d7 %2 cells \u00b7 %3 \u00d7 %4 m \u00b7 %5 cm/cell")
                 .arg(m.width)
                 .arg(m.height)
                 .arg(m.widthMetres(), 0, 'f', 1)
                 .arg(m.heightMetres(), 0, 'f', 1)
                 .arg(m.resolution * 100.0, 0, 'g', 3);
    const double area = m.known_cells * m.resolution * m.resolution;
    lines << tr("known %1 m\u00b2 \u00b7 revision %2").arg(area, 0, 'f', 1).arg(m.revision);
  } else {
    lines << tr("world frame \u00b7 x right \u00b7 y up");
  }
  if (has_pose_) {
    lines << tr("pose x %1 m \u00b7 y %2 m \u00b7 \u03b8 %3\u00b0")
                 .arg(coordinate(pose_.x, 2), coordinate(pose_.y, 2),
                      coordinate(radToDeg(normalizeAngle(pose_.theta)), 1));
  }
  double w = QFontMetricsF(bold).horizontalAdvance(title);
  for (const QString& s : lines) w = std::max(w, fm.horizontalAdvance(s));
  const QRectF info(left_gap, top_gap, w + 2 * pad, line * (lines.size() + 1) + pad);
  drawPanel(p, info);
  p.setFont(bold);
  p.setPen(kText);
  p.drawText(QPointF(info.left() + pad, info.top() + pad / 2 + fm.ascent() + 1), title);
  p.setFont(f);
  p.setPen(kTextDim);
  for (int i = 0; i < lines.size(); ++i) {
    p.drawText(QPointF(info.left() + pad, info.top() + pad / 2 + fm.ascent() + 1 + line * (i + 1)),
               lines[i]);
  }

  // Top right: the legend.
  {
    struct Entry {
      QColor colour;
      QString text;
      bool line;
    };
    std::vector<Entry> entries = {{kFree, tr("free"), false},
                                  {kOccupied, tr("occupied"), false},
                                  {kUnknown, tr("unknown"), false},
                                  {kPath, tr("path"), true}};
    // The costmap's colours while a layer is shown.
    if (costmap_ && std::any_of(layers_.begin(), layers_.end(),
                                [](const CostOverlay& o) { return o.visible; })) {
      const auto opaque = [](uint8_t cost) {
        const QRgb c = costColour(cost);
        const int a = std::max(1, qAlpha(c));
        return QColor(qRed(c) * 255 / a, qGreen(c) * 255 / a, qBlue(c) * 255 / a);
      };
      entries.push_back({opaque(254), tr("lethal"), false});
      entries.push_back({opaque(253), tr("inscribed"), false});
      entries.push_back({opaque(200), tr("inflated"), false});
    }
    double tw = 0;
    for (const Entry& e : entries) tw += 14 + 4 + fm.horizontalAdvance(e.text) + 12;
    const QRectF box(width() - pad - tw - pad, top_gap, tw + pad, line + pad / 2);
    drawPanel(p, box);
    double x = box.left() + pad;
    const double cy = box.center().y();
    for (const Entry& e : entries) {
      if (e.line) {
        p.setPen(QPen(e.colour, 2.4, Qt::SolidLine, Qt::RoundCap));
        p.drawLine(QPointF(x + 1, cy), QPointF(x + 13, cy));
      } else {
        p.setPen(QPen(QColor(255, 255, 255, 150), 1.0));
        p.setBrush(e.colour);
        p.drawRect(QRectF(x + 1, cy - 5, 11, 10));
      }
      p.setPen(kTextDim);
      p.drawText(QPointF(x + 18, cy + fm.ascent() / 2 - 1), e.text);
      x += 14 + 4 + fm.horizontalAdvance(e.text) + 12;
    }
  }

  // Bottom right: a scale bar.
  paintScaleBar(p, size(), view_.scale(), 90.0, fm, kText, kPanel);

  // Bottom left: the cursor's world position and the cell under it.
  if (hovering_) {
    const QPointF wpos = toWorld(hover_pos_);
    QString text = tr("x %1 m   y %2 m").arg(coordinate(wpos.x(), 2), coordinate(wpos.y(), 2));
    if (map_) {
      const int cx = static_cast<int>(std::floor((wpos.x() - map_->origin_x) / map_->resolution));
      const int cy = static_cast<int>(std::floor((wpos.y() - map_->origin_y) / map_->resolution));
      if (cx >= 0 && cy >= 0 && cx < map_->width && cy < map_->height) {
        const int v = map_->at(cx, cy);
        text +=
            tr("   cell %1, %2: %3").arg(cx).arg(cy).arg(v < 0 ? tr("unknown") : tr("%1 %").arg(v));
      }
    }
    const double tw = fm.horizontalAdvance(text);
    const QRectF box(pad, height() - pad - line - pad / 2, tw + 2 * pad, line + pad / 2);
    drawPanel(p, box);
    p.setPen(kText);
    p.drawText(box, Qt::AlignCenter, text);
  }

  // Centre: why there is no map; bottom: the banner over one.
  const QString text = !map_ ? placeholder_ : banner_;
  if (!text.isEmpty()) {
    QFont big = f;
    big.setPixelSize(15);
    const QFontMetricsF bm(big);
    const double tw = bm.horizontalAdvance(text);
    const double bh = bm.height() + 14;
    const QRectF box(width() / 2.0 - tw / 2 - 14,
                     map_ ? height() - pad - bh - (line + 14) - pad : height() * 0.4, tw + 28, bh);
    drawPanel(p, box);
    p.setFont(big);
    p.setPen(kText);
    p.drawText(box, Qt::AlignCenter, text);
  }
}

}  // namespace lidarmap::widgets
