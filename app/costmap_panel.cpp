#include "costmap_panel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "costmap/footprint.h"
#include "inflation_profile_view.h"

namespace lidarmap::app {

namespace {

constexpr int kRadiusSteps = 150;    // slider: 1 cm per step
constexpr int kScalingSteps = 1000;  // slider: log scale from kMinScaling to kMaxScaling

const char* layerName(session::CostLayer l) {
  switch (l) {
    case session::CostLayer::kStatic:
      return "Static";
    case session::CostLayer::kObstacle:
      return "Obstacle";
    case session::CostLayer::kInflation:
      return "Inflation";
    case session::CostLayer::kMaster:
      return "Master";
  }
  return "";
}

}  // namespace

CostmapPanel::CostmapPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(8, 6, 8, 6);

  auto* layers = new QGroupBox(tr("Layers over the map"), this);
  auto* lg = new QGridLayout(layers);
  const QString tips[] = {
      tr("The live map as costs: lethal where the map is occupied"),
      tr("Scan endpoints within obstacle_range, cleared by the beams (moving things)"),
      tr("Costs around lethal cells: inscribed (cyan) and decaying (red to blue)"),
      tr("All layers combined: what a planner plans on")};
  for (std::size_t k = 0; k < session::kCostLayerCount; ++k) {
    const auto l = static_cast<session::CostLayer>(k);
    auto* box = new QCheckBox(tr(layerName(l)), layers);
    box->setObjectName(QStringLiteral("costLayer%1").arg(QString::fromLatin1(layerName(l))));
    box->setToolTip(tips[k]);
    connect(box, &QCheckBox::toggled, this, [this, l](bool on) { emit layerToggled(l, on); });
    layer_boxes_[k] = box;
    lg->addWidget(box, static_cast<int>(k / 2), static_cast<int>(k % 2));
  }
  footprint_box_ = new QCheckBox(tr("Footprint"), layers);
  footprint_box_->setObjectName(QStringLiteral("showFootprint"));
  footprint_box_->setChecked(true);
  footprint_box_->setToolTip(tr("The robot's padded outline at its pose"));
  connect(footprint_box_, &QCheckBox::toggled, this, &CostmapPanel::footprintToggled);
  objects_box_ = new QCheckBox(tr("Objects"), layers);
  objects_box_->setObjectName(QStringLiteral("showObjects"));
  objects_box_->setChecked(true);
  objects_box_->setToolTip(tr("Tracked objects with their diameter; moving ones in yellow"));
  connect(objects_box_, &QCheckBox::toggled, this, &CostmapPanel::objectsToggled);
  lg->addWidget(footprint_box_, 2, 0);
  lg->addWidget(objects_box_, 2, 1);
  layout->addWidget(layers);

  auto* inflation = new QGroupBox(tr("Inflation"), this);
  auto* ig = new QGridLayout(inflation);
  radius_spin_ = new QDoubleSpinBox(inflation);
  radius_spin_->setObjectName(QStringLiteral("inflationRadiusSpin"));
  radius_spin_->setRange(0.0, kMaxInflationRadius);
  radius_spin_->setDecimals(2);
  radius_spin_->setSingleStep(0.01);
  radius_spin_->setSuffix(tr(" m"));
  radius_spin_->setKeyboardTracking(false);
  radius_spin_->setToolTip(tr("inflation_radius: cells farther from every obstacle stay free"));
  radius_slider_ = new QSlider(Qt::Horizontal, inflation);
  radius_slider_->setObjectName(QStringLiteral("inflationRadiusSlider"));
  radius_slider_->setRange(0, kRadiusSteps);
  scaling_spin_ = new QDoubleSpinBox(inflation);
  scaling_spin_->setObjectName(QStringLiteral("costScalingSpin"));
  scaling_spin_->setRange(kMinScaling, kMaxScaling);
  scaling_spin_->setDecimals(1);
  scaling_spin_->setSingleStep(0.5);
  scaling_spin_->setSuffix(tr(" /m"));
  scaling_spin_->setKeyboardTracking(false);
  scaling_spin_->setToolTip(
      tr("cost_scaling_factor: how fast the cost falls off outside the inscribed radius"));
  scaling_slider_ = new QSlider(Qt::Horizontal, inflation);
  scaling_slider_->setObjectName(QStringLiteral("costScalingSlider"));
  scaling_slider_->setRange(0, kScalingSteps);
  ig->addWidget(new QLabel(tr("inflation_radius"), inflation), 0, 0);
  ig->addWidget(radius_slider_, 0, 1);
  ig->addWidget(radius_spin_, 0, 2);
  ig->addWidget(new QLabel(tr("cost_scaling_factor"), inflation), 1, 0);
  ig->addWidget(scaling_slider_, 1, 1);
  ig->addWidget(scaling_spin_, 1, 2);
  profile_ = new widgets::InflationProfileView(inflation);
  profile_->setObjectName(QStringLiteral("inflationProfile"));
  profile_->setMinimumHeight(130);
  ig->addWidget(profile_, 2, 0, 1, 3);
  layout->addWidget(inflation);

  connect(radius_spin_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
          [this](double) { valuesEdited(); });
  connect(scaling_spin_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
          [this](double) { valuesEdited(); });
  connect(radius_slider_, &QSlider::valueChanged, this, &CostmapPanel::radiusFromSlider);
  connect(scaling_slider_, &QSlider::valueChanged, this, &CostmapPanel::scalingFromSlider);

  dmin_label_ = new QLabel(this);
  dmin_label_->setObjectName(QStringLiteral("minDetectableLabel"));
  dmin_label_->setWordWrap(true);
  dmin_label_->setToolTip(
      tr("D_min = 2\u00b7r\u00b7sin(\u03b1/2): the smallest object two neighbouring beams "
         "resolve at range r"));
  layout->addWidget(dmin_label_);
  status_label_ = new QLabel(this);
  status_label_->setObjectName(QStringLiteral("costmapStatus"));
  status_label_->setWordWrap(true);
  status_label_->setStyleSheet(QStringLiteral("color: #8d97a5;"));
  layout->addWidget(status_label_);
  layout->addStretch(1);

  inscribed_radius_ = costmap::Footprint::labRobot(0.01).inscribedRadius();
  session::Snapshot empty;
  showSnapshot(empty);
}

void CostmapPanel::setInflation(double inflation_radius, double cost_scaling_factor) {
  {
    const QSignalBlocker a(radius_spin_), b(scaling_spin_);
    radius_spin_->setValue(inflation_radius);
    scaling_spin_->setValue(cost_scaling_factor);
  }
  syncSliders();
  profile_->setParameters(radius_spin_->value(), scaling_spin_->value(), inscribed_radius_);
}

double CostmapPanel::inflationRadius() const { return radius_spin_->value(); }
double CostmapPanel::costScalingFactor() const { return scaling_spin_->value(); }

void CostmapPanel::setLayerChecked(session::CostLayer layer, bool on) {
  QCheckBox* box = layer_boxes_[static_cast<std::size_t>(layer)];
  const QSignalBlocker block(box);
  box->setChecked(on);
}

bool CostmapPanel::layerChecked(session::CostLayer layer) const {
  return layer_boxes_[static_cast<std::size_t>(layer)]->isChecked();
}

void CostmapPanel::syncSliders() {
  const QSignalBlocker a(radius_slider_), b(scaling_slider_);
  radius_slider_->setValue(static_cast<int>(std::lround(radius_spin_->value() * 100.0)));
  const double f =
      std::log(scaling_spin_->value() / kMinScaling) / std::log(kMaxScaling / kMinScaling);
  scaling_slider_->setValue(static_cast<int>(std::lround(f * kScalingSteps)));
}

void CostmapPanel::radiusFromSlider(int value) { radius_spin_->setValue(value / 100.0); }

void CostmapPanel::scalingFromSlider(int value) {
  const double f = static_cast<double>(value) / kScalingSteps;
  const double v = kMinScaling * std::pow(kMaxScaling / kMinScaling, f);
  // Round as the spin box shows it; the slider then stays where the user put it.
  const QSignalBlocker keep(scaling_slider_);
  scaling_spin_->setValue(std::round(v * 10.0) / 10.0);
}

void CostmapPanel::valuesEdited() {
  if (!scaling_slider_->isSliderDown()) syncSliders();
  profile_->setParameters(radius_spin_->value(), scaling_spin_->value(), inscribed_radius_);
  emit inflationChanged(radius_spin_->value(), scaling_spin_->value());
}

void CostmapPanel::showSnapshot(const session::Snapshot& s) {
  if (s.costmap && s.costmap->inscribed_radius != inscribed_radius_) {
    inscribed_radius_ = s.costmap->inscribed_radius;
    profile_->setParameters(radius_spin_->value(), scaling_spin_->value(), inscribed_radius_);
  }
  QString dmin;
  if (s.angle_increment > 0.0) {
    QStringList parts;
    for (const session::MinDetectable& m : s.min_detectable) {
      parts << tr("%1 m: <b>%2 mm</b>").arg(m.range, 0, 'g', 3).arg(m.size * 1000.0, 0, 'f', 1);
    }
    dmin = tr("Smallest resolvable object D<sub>min</sub> at %1\u00b0 steps:<br>%2")
               .arg(s.angle_increment * 180.0 / M_PI, 0, 'f', 2)
               .arg(parts.join(QStringLiteral(" \u00b7 ")));
  } else {
    dmin = tr("Smallest resolvable object D<sub>min</sub>: no scan yet");
  }
  if (dmin_label_->text() != dmin) dmin_label_->setText(dmin);

  QString status;
  if (s.costmap && s.costmap->layer(session::CostLayer::kMaster)) {
    const session::CostImage& m = *s.costmap->layer(session::CostLayer::kMaster);
    std::size_t moving = 0;
    if (s.objects) {
      moving = static_cast<std::size_t>(
          std::count_if(s.objects->begin(), s.objects->end(),
                        [](const session::SeenObject& o) { return o.moving; }));
    }
    status = tr("%1 \u00d7 %2 cells \u00b7 inscribed %3 m \u00b7 update %4 ms \u00b7 rev %5\n"
                "%6 objects tracked, %7 moving")
                 .arg(m.width)
                 .arg(m.height)
                 .arg(s.costmap->inscribed_radius, 0, 'f', 2)
                 .arg(s.costmap->update_ms, 0, 'f', 1)
                 .arg(s.costmap->revision)
                 .arg(s.objects ? s.objects->size() : 0)
                 .arg(moving);
  } else {
    status = tr("No costmap yet: it follows the map");
  }
  if (status_label_->text() != status) status_label_->setText(status);
}

QString CostmapPanel::minDetectableText() const { return dmin_label_->text(); }
QString CostmapPanel::statusText() const { return status_label_->text(); }

}  // namespace lidarmap::app
