#pragma once

#include <QElapsedTimer>
#include <QImage>
#include <QPointF>
#include <QPolygonF>
#include <QRectF>
#include <QString>
#include <QWidget>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "costmap/point2d.h"
#include "geometry/pose2d.h"
#include "session/cost_image.h"
#include "session/map_image.h"
#include "session/seen_object.h"
#include "view_transform.h"

class QTimer;

namespace lidarmap::widgets {

class EditOverlay;
class MeasureOverlay;

// Draws an occupancy map the way map_server's images and RViz show one: free cells light,
// occupied cells dark, unknown cells mid-grey (intermediate occupancy shaded between free and
// occupied), with the robot's pose as an arrow, its path as a line, a metric grid, the map
// origin's axes (x red, y green) and a scale bar. World frame: x right, y up, metres.
//
// Interaction: the wheel zooms about the cursor, a left or middle drag pans, a double click fits.
// Until the user zooms or pans, the view keeps the known part of the map and the robot in view
// as the map grows (with hysteresis, so it does not breathe with every update).
//
// Drawing cost does not grow with the map: each map revision has a pyramid of images, level k
// with one pixel per 2^k x 2^k cells keeping the highest occupancy of the cells it covers (so
// walls stay visible when zoomed out); a paint draws the visible part of the level that matches
// the zoom, and a level is converted from the cells (in one pass) at the first paint that needs
// it, so a new revision of a large map viewed whole costs a small image, not a full-size one.
// After a conversion that took long (a huge map), the next revision waits three times as long,
// the older one drawn meanwhile, so that conversions keep to a quarter of the GUI thread. The
// path is simplified as poses arrive (1 cm tolerance; a longer trajectory only adds its new poses)
// and clipped and thinned to the screen per paint. It never opens a socket or a file.
//
// Costmap overlays (each layer on its own toggle, drawn in the order static, obstacle,
// inflation, master over the map) use RViz's costmap colours: lethal magenta, inscribed cyan,
// inflated costs a gradient from blue (low) through to red (high), free and unknown transparent.
// Each layer has such a pyramid too (pixels keep the highest cost), built per CostImage as drawn.
// The robot's footprint is outlined at its pose; tracked objects are circled at their diameter and
// labelled with it in mm, moving ones highlighted.
class MapView : public QWidget {
  Q_OBJECT

 public:
  explicit MapView(QWidget* parent = nullptr);

  // Shows `map` (nullptr: no map). The image is rebuilt only when the pointer changes.
  void setMap(std::shared_ptr<const session::MapImage> map);
  std::shared_ptr<const session::MapImage> map() const { return map_; }
  void setPose(const Pose2D& pose);
  void clearPose();
  bool hasPose() const { return has_pose_; }
  const Pose2D& pose() const { return pose_; }
  // The path, oldest pose first (nullptr: none).
  void setTrajectory(std::shared_ptr<const std::vector<Pose2D>> trajectory);
  std::shared_ptr<const std::vector<Pose2D>> trajectory() const { return trajectory_; }
  // The costmap layers (nullptr: none). Layer images are rebuilt only for new CostImages.
  void setCostmap(std::shared_ptr<const session::CostmapImages> costmap);
  std::shared_ptr<const session::CostmapImages> costmap() const { return costmap_; }
  void setCostLayerVisible(session::CostLayer layer, bool on);
  bool costLayerVisible(session::CostLayer layer) const {
    return layers_[static_cast<std::size_t>(layer)].visible;
  }
  // The footprint polygon in the world frame (nullptr: none).
  void setFootprint(std::shared_ptr<const std::vector<costmap::Point2D>> footprint);
  std::shared_ptr<const std::vector<costmap::Point2D>> footprint() const { return footprint_; }
  void setShowFootprint(bool on);
  bool showFootprint() const { return show_footprint_; }
  // The particle filter's particle poses and the best one's index (nullptr: none), drawn as
  // small arrows.
  void setParticles(std::shared_ptr<const std::vector<Pose2D>> particles, int best);
  std::shared_ptr<const std::vector<Pose2D>> particles() const { return particles_; }
  // Tracked objects (nullptr: none).
  void setObjects(std::shared_ptr<const std::vector<session::SeenObject>> objects);
  std::shared_ptr<const std::vector<session::SeenObject>> objects() const { return objects_; }
  void setShowObjects(bool on);
  bool showObjects() const { return show_objects_; }
  // How often cost layer images were built, and which layers the last paint drew (tests).
  uint64_t costImageBuilds() const { return cost_image_builds_; }
  bool costLayerDrawn(session::CostLayer layer) const {
    return layers_[static_cast<std::size_t>(layer)].drawn;
  }
  // The colour (ARGB, premultiplied) a cost is drawn with; transparent for free and unknown.
  static QRgb costColour(uint8_t cost);

  // Forgets map, pose and path, and fits again when the next map comes.
  void clear();

  // Shown in the middle while there is no map.
  void setPlaceholderText(const QString& text);
  // Shown at the bottom over the map (e.g. "Disconnected — showing the last map"); empty: none.
  void setBanner(const QString& text);
  QString banner() const { return banner_; }

  void setShowGrid(bool on);
  void setShowPath(bool on);
  bool showGrid() const { return show_grid_; }
  bool showPath() const { return show_path_; }

  // How often a map was converted into images (tests: once per revision, not per paint).
  uint64_t imageBuilds() const { return image_builds_; }
  // Pyramid levels of the current image (0 before the first paint with a map).
  int imageLevels() const { return static_cast<int>(levels_.size()); }

  double pixelsPerMetre() const { return view_.scale(); }
  bool autoFit() const { return view_.autoFit(); }
  // World (m) <-> widget pixels.
  QPointF toWidget(double x, double y) const;
  QPointF toWorld(const QPointF& widget_pos) const;
  // The colour a cell value (-1, 0..100) is drawn with.
  static QRgb cellColour(int value);
  // The measuring tool (never null, owned by the view): in its tool modes a click (a press and
  // release without dragging) adds a point instead of only panning; see measure_overlay.h.
  MeasureOverlay* measureOverlay() const { return measure_; }
  // The map editing tools (never null, owned by the view); see edit_overlay.h. Its tools take
  // clicks before the measuring tool (only one of them is active at a time).
  EditOverlay* editOverlay() const { return edit_; }

  QSize sizeHint() const override { return {900, 700}; }
  QSize minimumSizeHint() const override { return {240, 200}; }

 public slots:
  // Fits the known part of the map and the robot into the view and keeps doing so as the map
  // grows, until the user zooms or pans.
  void fit();
  void zoomIn();
  void zoomOut();

 signals:
  // The cursor's position in the world frame (m); emitted while hovering.
  void cursorMoved(QPointF world_xy);
  void viewChanged();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  // One level of the image pyramid: `cells` map cells per pixel side; pixel row 0 is the top.
  struct Level {
    QImage image;
    int cells = 1;
  };

  // A cost layer overlay: the CostImage its QImage shows (compared by identity).
  struct CostOverlay {
    bool visible = false;
    bool drawn = false;  // at the last paint
    std::shared_ptr<const session::CostImage> imaged;
    std::vector<QImage> levels;  // pyramid of `imaged`, each built when first drawn
    bool built = false;          // a level of `imaged` has been built
  };

  void rebuildImages();  // a new (empty) pyramid for map_, when it is not that of imaged_
  // Whether a newer revision may be converted now (else a timer repaints when it may).
  bool conversionDue();
  void noteConversion(qint64 took_ms);    // spaces the next one after a slow conversion
  const QImage& mapLevel(std::size_t k);  // level k of imaged_, built when first needed
  void paintCostLayers(QPainter& p);
  void paintFootprint(QPainter& p) const;
  void paintObjects(QPainter& p) const;
  void rebuildPath();  // path_ from trajectory_ (incrementally when it grew)
  void addPathPoint(const QPointF& q);
  QRectF contentBox() const;  // world box to fit: known map cells and the robot (empty: none)
  void autoFitIfNeeded();
  void applyFit();
  void zoomAbout(const QPointF& widget_pos, double factor);
  QRectF visibleWorld() const;

  void paintBackground(QPainter& p);
  void paintMap(QPainter& p);
  void paintGrid(QPainter& p) const;
  void paintOriginAxes(QPainter& p) const;
  void paintPath(QPainter& p) const;
  void paintRobot(QPainter& p) const;
  void paintOverlay(QPainter& p) const;

  std::shared_ptr<const session::MapImage> map_;
  std::shared_ptr<const session::MapImage> imaged_;  // the map levels_ show
  QImage background_;  // the gradient behind the map, for the widget's size
  std::vector<Level> levels_;
  QElapsedTimer conversion_clock_;
  qint64 convert_after_ms_ = 0;         // on conversion_clock_: no new revision converted before
  QTimer* conversion_timer_ = nullptr;  // child: repaints when the next conversion is due
  bool imaged_built_ = false;  // a level of imaged_ has been built (counted in image_builds_)
  uint64_t image_builds_ = 0;

  std::shared_ptr<const session::CostmapImages> costmap_;
  std::array<CostOverlay, session::kCostLayerCount> layers_;
  uint64_t cost_image_builds_ = 0;
  std::shared_ptr<const std::vector<costmap::Point2D>> footprint_;
  std::shared_ptr<const std::vector<session::SeenObject>> objects_;
  std::shared_ptr<const std::vector<Pose2D>> particles_;
  int best_particle_ = -1;
  void paintParticles(QPainter& p) const;
  bool show_footprint_ = true;
  bool show_objects_ = true;

  bool has_pose_ = false;
  Pose2D pose_;
  std::shared_ptr<const std::vector<Pose2D>> trajectory_;
  QPolygonF path_;                 // kept points of the simplified path, world metres
  std::vector<QPointF> path_run_;  // points after the last kept one (the newest is drawn)
  std::size_t path_from_ = 0;      // poses of trajectory_ the path has taken in
  QPointF path_last_;              // the last of them, to tell an extended trajectory

  QString placeholder_;
  QString banner_;
  bool show_grid_ = true;
  bool show_path_ = true;

  ViewTransform view_;   // the world frame is its view plane as is
  bool fitted_ = false;  // a fit to content has been applied since the last clear()

  bool hovering_ = false;
  QPointF hover_pos_;

  MeasureOverlay* measure_ = nullptr;  // child QObject
  EditOverlay* edit_ = nullptr;        // child QObject
  QPointF press_pos_;                  // where the left button went down
  bool press_moved_ = false;           // it moved more than a click's slack since
};

}  // namespace lidarmap::widgets
