#include "sensor_quality_panel.h"

#include "dark_chart.h"

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGraphicsLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

#include "geometry/pose2d.h"

using namespace QtCharts;

namespace lidarmap::app {

namespace {

constexpr int kRedrawMs = 100;         // redraws are coalesced: at most 10 a second
constexpr double kDeviceAhead = 90.0;  // LMS100 device angle straight ahead, deg
const QColor kRawColour(0x4a, 0x8f, 0xd8);
const QColor kMeanColour(0x38, 0xe0, 0xa0);
const QColor& kText = kChartText;

double rmseOf(const LaserScan& scan, const filter::WallRmseOptions& o, int* beams) {
  const filter::WallRmseResult r = filter::computeWallRmse({scan}, o);
  *beams = r.beams_used.empty() ? 0 : r.beams_used.front();
  return r.rmse.empty() ? std::nan("") : r.rmse.front();
}


// Units go in the chart's title: axis titles would take the little height a dock has.
QValueAxis* axis(QChart* chart, Qt::Alignment where, const char* format) {
  return darkAxis(chart, where, QString::fromLatin1(format));
}


// The axis' range with ticks at round values, at most about five (a dock is not tall: QtCharts
// elides labels that crowd). Ranges that are multiples of the tick interval get fixed ticks,
// others dynamic ones.
void setNiceRange(QValueAxis* a, double lo, double hi) {
  const double step = niceCeil((hi - lo) / 4.0);
  const double n = (hi - lo) / step;
  if (std::abs(n - std::round(n)) < 1e-9 && std::abs(lo / step - std::round(lo / step)) < 1e-9) {
    a->setTickType(QValueAxis::TicksFixed);
    a->setTickCount(static_cast<int>(std::lround(n)) + 1);
  } else {
    a->setTickType(QValueAxis::TicksDynamic);
    a->setTickAnchor(0.0);
    a->setTickInterval(step);
  }
  a->setRange(lo, hi);
}

}  // namespace

SensorQualityPanel::SensorQualityPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(8, 6, 8, 6);

  auto* setup = new QGroupBox(tr("Wall RMSE check"), this);
  auto* form = new QFormLayout(setup);
  auto* sector_row = new QHBoxLayout;
  const auto angleSpin = [setup](const char* name, double value) {
    auto* s = new QDoubleSpinBox(setup);
    s->setObjectName(QString::fromLatin1(name));
    s->setRange(-45.0, 225.0);
    s->setDecimals(2);
    s->setSingleStep(0.5);
    s->setSuffix(QStringLiteral("\u00b0"));
    s->setValue(value);
    s->setKeyboardTracking(false);
    return s;
  };
  start_spin_ = angleSpin("sectorStartSpin", options_.sector_start_deg);
  end_spin_ = angleSpin("sectorEndSpin", options_.sector_end_deg);
  start_spin_->setToolTip(tr("First beam of the sector, device angle (90\u00b0 = straight ahead)"));
  end_spin_->setToolTip(tr("Last beam of the sector, device angle"));
  sector_row->addWidget(start_spin_);
  sector_row->addWidget(new QLabel(QStringLiteral("\u2013"), setup));
  sector_row->addWidget(end_spin_);
  form->addRow(tr("Sector"), sector_row);

  known_spin_ = new QDoubleSpinBox(setup);
  known_spin_->setObjectName(QStringLiteral("knownDistanceSpin"));
  known_spin_->setRange(0.5, 20.0);  // the LMS100's range
  known_spin_->setDecimals(3);
  known_spin_->setSingleStep(0.001);
  known_spin_->setSuffix(tr(" m"));
  known_spin_->setValue(options_.known_distance);
  known_spin_->setKeyboardTracking(false);
  known_spin_->setToolTip(tr("The wall's perpendicular distance from the scanner, measured"));
  form->addRow(tr("Known distance"), known_spin_);

  auto* mean_row = new QHBoxLayout;
  mean_spin_ = new QSpinBox(setup);
  mean_spin_->setObjectName(QStringLiteral("meanScansSpin"));
  mean_spin_->setRange(1, 100);
  mean_spin_->setValue(10);
  mean_spin_->setKeyboardTracking(false);
  mean_spin_->setToolTip(
      tr("Software mean filter over N scans (1 = off; the LMS100 takes 2..100)"));
  mode_box_ = new QComboBox(setup);
  mode_box_->setObjectName(QStringLiteral("meanModeBox"));
  mode_box_->addItem(tr("one per N (device)"));
  mode_box_->addItem(tr("sliding"));
  mode_box_->setToolTip(
      tr("One per N: one averaged scan per N scans, as the device's filter and lidarmap-cli "
         "rmse --mean N. Sliding: the mean over the last N scans, one per scan."));
  auto* reset_button = new QPushButton(tr("Restart"), setup);
  reset_button->setObjectName(QStringLiteral("rmseRestart"));
  reset_button->setToolTip(tr("Forget the series and start afresh from the next scan"));
  mean_row->addWidget(mean_spin_);
  mean_row->addWidget(mode_box_, 1);
  mean_row->addWidget(reset_button);
  form->addRow(tr("Mean filter N"), mean_row);
  layout->addWidget(setup);

  for (QDoubleSpinBox* s : {start_spin_, end_spin_, known_spin_}) {
    connect(s, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            &SensorQualityPanel::optionsEdited);
  }
  connect(mean_spin_, QOverload<int>::of(&QSpinBox::valueChanged), this,
          &SensorQualityPanel::optionsEdited);
  connect(mode_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          &SensorQualityPanel::optionsEdited);
  connect(reset_button, &QPushButton::clicked, this, &SensorQualityPanel::reset);

  summary_label_ = new QLabel(this);
  summary_label_->setObjectName(QStringLiteral("rmseSummary"));
  summary_label_->setWordWrap(true);
  summary_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(summary_label_);

  // RMSE per scan over time.
  QChart* chart = darkChart(tr("RMSE per scan (mm) over time (s)"));
  raw_line_ = new QLineSeries(chart);
  raw_line_->setName(tr("raw"));
  raw_line_->setPen(QPen(kRawColour, 1.2));
  mean_line_ = new QLineSeries(chart);
  mean_line_->setName(tr("mean filter"));
  mean_line_->setPen(QPen(kMeanColour, 1.8));
  chart->addSeries(raw_line_);
  chart->addSeries(mean_line_);
  rmse_x_ = axis(chart, Qt::AlignBottom, "%.0f");
  rmse_y_ = axis(chart, Qt::AlignLeft, "%.0f");
  for (QLineSeries* s : {raw_line_, mean_line_}) {
    s->setUseOpenGL(false);
    s->attachAxis(rmse_x_);
    s->attachAxis(rmse_y_);
  }
  setNiceRange(rmse_x_, 0.0, 10.0);
  setNiceRange(rmse_y_, 0.0, 40.0);
  rmse_view_ = new QChartView(chart, this);
  rmse_view_->setObjectName(QStringLiteral("rmseChart"));
  rmse_view_->setRenderHint(QPainter::Antialiasing);
  rmse_view_->setMinimumHeight(170);
  layout->addWidget(rmse_view_, 1);

  // The current scan's sector: each beam's error, raw and with the sliding mean.
  QChart* profile = darkChart(tr("This scan: y \u2212 known (mm) across the sector (\u00b0)"));
  profile_zero_ = new QLineSeries(profile);
  profile_zero_->setName(tr("known distance"));
  profile_zero_->setPen(QPen(QColor(0xe0, 0xa8, 0x3c), 1.0, Qt::DashLine));
  profile_raw_ = new QScatterSeries(profile);
  profile_raw_->setName(tr("raw"));
  profile_raw_->setMarkerSize(5.0);
  profile_raw_->setColor(kRawColour);
  profile_raw_->setBorderColor(kRawColour);
  profile_mean_ = new QLineSeries(profile);
  profile_mean_->setName(tr("mean filter"));
  profile_mean_->setPen(QPen(kMeanColour, 2.0));
  profile->addSeries(profile_zero_);
  profile->addSeries(profile_raw_);
  profile->addSeries(profile_mean_);
  profile_x_ = axis(profile, Qt::AlignBottom, "%.0f");
  profile_y_ = axis(profile, Qt::AlignLeft, "%.0f");
  for (QXYSeries* s :
       std::initializer_list<QXYSeries*>{profile_zero_, profile_raw_, profile_mean_}) {
    s->attachAxis(profile_x_);
    s->attachAxis(profile_y_);
  }
  setNiceRange(profile_y_, -50.0, 50.0);
  profile_view_ = new QChartView(profile, this);
  profile_view_->setObjectName(QStringLiteral("sectorProfileChart"));
  profile_view_->setRenderHint(QPainter::Antialiasing);
  profile_view_->setMinimumHeight(170);
  layout->addWidget(profile_view_, 1);

  current_label_ = new QLabel(this);
  current_label_->setObjectName(QStringLiteral("rmseCurrent"));
  current_label_->setWordWrap(true);
  layout->addWidget(current_label_);

  note_label_ = new QLabel(tr("Every scan counts (not one per redraw). Datasheet: \u03c3 12 mm "
                              "+ systematic \u2264 \u00b130 mm."),
                           this);
  note_label_->setToolTip(
      tr("Each snapshot the window gets (at most 30 a second) carries the last 128 scans, and "
         "the panel takes every one it has not seen; only when more than 128 pass between two "
         "snapshots (a replay at max speed) are some missed, and those are counted as skipped.\n"
         "The LMS100 datasheet: statistical error \u03c3 12 mm, systematic error within "
         "\u00b130 mm. The mean filter divides the first by \u221aN; the second stays, so the "
         "filtered RMSE levels off at the systematic error."));
  note_label_->setObjectName(QStringLiteral("rmseNote"));
  note_label_->setWordWrap(true);
  note_label_->setStyleSheet(QStringLiteral("color: #8d97a5;"));
  layout->addWidget(note_label_);

  redraw_timer_ = new QTimer(this);
  redraw_timer_->setSingleShot(true);
  redraw_timer_->setInterval(kRedrawMs);
  connect(redraw_timer_, &QTimer::timeout, this, &SensorQualityPanel::redraw);
  // In a dock that becomes the current tab, the charts catch up (no show event then).
  if (auto* dock = qobject_cast<QDockWidget*>(parent)) {
    connect(dock, &QDockWidget::visibilityChanged, this, [this](bool shown) {
      if (shown) scheduleRedraw();
    });
  }

  optionsEdited();
}

SensorQualityPanel::~SensorQualityPanel() = default;

void SensorQualityPanel::setSector(double start_deg, double end_deg) {
  {
    const QSignalBlocker a(start_spin_), b(end_spin_);
    start_spin_->setValue(start_deg);
    end_spin_->setValue(end_deg);
  }
  optionsEdited();
}

void SensorQualityPanel::setKnownDistance(double metres) { known_spin_->setValue(metres); }

void SensorQualityPanel::setMeanScans(int n) { mean_spin_->setValue(n); }

void SensorQualityPanel::setSlidingMean(bool sliding) {
  mode_box_->setCurrentIndex(sliding ? 1 : 0);
}

filter::WallRmseOptions SensorQualityPanel::options() const { return options_; }

int SensorQualityPanel::meanScans() const { return mean_spin_->value(); }

bool SensorQualityPanel::slidingMean() const { return mode_box_->currentIndex() == 1; }

void SensorQualityPanel::optionsEdited() {
  filter::WallRmseOptions o;
  o.sector_start_deg = start_spin_->value();
  o.sector_end_deg = end_spin_->value();
  o.known_distance = known_spin_->value();
  options_ = o;
  reset();
}

void SensorQualityPanel::reset() {
  raw_.clear();
  mean_.clear();
  first_stamp_.reset();
  skipped_ = 0;
  sector_beams_ = 0;
  current_.reset();
  current_mean_.reset();
  series_filter_.reset();
  live_filter_.reset();
  const int n = mean_spin_->value();
  if (n >= 2) {
    filter::MeanFilterOptions mo;
    mo.scans = n;
    mo.mode =
        slidingMean() ? filter::MeanFilterOptions::kSliding : filter::MeanFilterOptions::kDevice;
    series_filter_ = std::make_unique<filter::MeanFilter>(mo);
    mo.mode = filter::MeanFilterOptions::kSliding;
    live_filter_ = std::make_unique<filter::MeanFilter>(mo);
  }
  mean_line_->setName(n >= 2 ? tr("mean N=%1").arg(n) : tr("mean filter off"));
  profile_mean_->setName(n >= 2 ? tr("mean of last %1").arg(n) : tr("mean filter off"));
  updateTexts();
  scheduleRedraw();
}

void SensorQualityPanel::showSnapshot(const session::Snapshot& s) {
  if (!s.scan || s.scan_index == 0) return;
  const session::ScanList& recent = *s.recent_scans;
  // Scans of the snapshot by number: recent[k] is scan first + k.
  const uint64_t n = recent.empty() ? 1 : recent.size();
  const uint64_t first = s.scan_index - n + 1;
  const auto scanAt = [&](uint64_t index) -> const std::shared_ptr<const LaserScan>& {
    return recent.empty() ? s.scan : recent[index - first];
  };
  // A new session numbers its scans from 1 again: start afresh when the numbers went back or
  // the scan this panel took last is not where it was.
  if (last_scan_ &&
      (s.scan_index < last_index_ || (last_index_ >= first && scanAt(last_index_) != last_scan_))) {
    reset();
    last_index_ = 0;
    last_scan_.reset();
  }
  if (s.scan_index == last_index_) return;
  uint64_t from = last_index_ + 1;
  if (last_index_ == 0) {
    // The first snapshot: every scan it has; those before it (a busy machine at max replay
    // speed can number more than kRecentScans before the first snapshot) were missed.
    skipped_ += first - 1;
    from = first;
  } else if (first > from) {
    skipped_ += first - from;  // more than kRecentScans passed since the last snapshot seen
    from = first;
  }
  for (uint64_t i = from; i <= s.scan_index; ++i) addScan(*scanAt(i), i);
  last_index_ = s.scan_index;
  last_scan_ = s.scan;
  current_ = s.scan;
  scheduleRedraw();
}

void SensorQualityPanel::addScan(const LaserScan& scan, uint64_t index) {
  if (!first_stamp_) first_stamp_ = scan.stamp;
  const double t = scan.stamp - *first_stamp_;
  const bool valid = filter::validateWallRmseOptions(options_).ok();
  if (valid) sector_beams_ = filter::sectorBeamCount(scan, options_);
  int beams = 0;
  const double raw = valid ? rmseOf(scan, options_, &beams) : std::nan("");
  if (!std::isnan(raw)) raw_.push_back({index, t, raw, beams});
  current_raw_rmse_ = raw;
  if (series_filter_) {
    if (std::optional<LaserScan> m = series_filter_->add(scan)) {
      const double v = valid ? rmseOf(*m, options_, &beams) : std::nan("");
      if (!std::isnan(v)) mean_.push_back({index, m->stamp - *first_stamp_, v, beams});
    }
  }
  current_mean_.reset();
  current_mean_rmse_ = std::nan("");
  if (live_filter_) {
    current_mean_ = live_filter_->add(scan);
    if (current_mean_ && valid) current_mean_rmse_ = rmseOf(*current_mean_, options_, &beams);
  }
}

SensorQualityPanel::Stats SensorQualityPanel::stats(const std::vector<Point>& series) {
  Stats st;
  if (series.empty()) return st;
  st.min = st.max = series.front().rmse;
  double sum = 0.0;
  for (const Point& p : series) {
    sum += p.rmse;
    st.min = std::min(st.min, p.rmse);
    st.max = std::max(st.max, p.rmse);
  }
  st.scans = series.size();
  st.mean = sum / static_cast<double>(st.scans);
  if (st.scans > 1) {
    double sq = 0.0;
    for (const Point& p : series) sq += (p.rmse - st.mean) * (p.rmse - st.mean);
    st.std = std::sqrt(sq / static_cast<double>(st.scans - 1));
  }
  return st;
}

QString SensorQualityPanel::summaryText() const { return summary_label_->text(); }

QString SensorQualityPanel::currentText() const { return current_label_->text(); }

void SensorQualityPanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  scheduleRedraw();
}

void SensorQualityPanel::scheduleRedraw() {
  if (!redraw_timer_->isActive()) redraw_timer_->start();
}

void SensorQualityPanel::updateTexts() {
  const auto status = filter::validateWallRmseOptions(options_);
  if (!status.ok()) {
    summary_label_->setText(tr("The sector needs start \u2264 end."));
    summary_label_->setStyleSheet(QStringLiteral("color: #e05d5d;"));
    return;
  }
  summary_label_->setStyleSheet(QString());
  if (raw_.empty()) {
    summary_label_->setText(current_ && sector_beams_ == 0
                                ? tr("No beam of the scan lies in %1\u00b0\u2013%2\u00b0.")
                                      .arg(options_.sector_start_deg)
                                      .arg(options_.sector_end_deg)
                                : tr("Waiting for scans of a wall at %1 m \u2026")
                                      .arg(options_.known_distance, 0, 'f', 3));
    return;
  }
  const Stats r = stats(raw_);
  QString text = tr("%1 scans, %2 beams in %3\u00b0\u2013%4\u00b0, wall at %5 m<br>"
                    "<b>raw</b> RMSE %6 mm (min %7, max %8, sd %9)")
                     .arg(r.scans)
                     .arg(sector_beams_)
                     .arg(options_.sector_start_deg)
                     .arg(options_.sector_end_deg)
                     .arg(options_.known_distance, 0, 'f', 3)
                     .arg(r.mean * 1000.0, 0, 'f', 2)
                     .arg(r.min * 1000.0, 0, 'f', 2)
                     .arg(r.max * 1000.0, 0, 'f', 2)
                     .arg(r.std * 1000.0, 0, 'f', 2);
  if (series_filter_) {
    const Stats m = stats(mean_);
    if (m.scans > 0) {
      text += tr("<br><b>mean N=%1</b> RMSE %2 mm over %3 %4 (\u00d7%5 better; \u221aN = %6)")
                  .arg(meanScans())
                  .arg(m.mean * 1000.0, 0, 'f', 2)
                  .arg(m.scans)
                  .arg(slidingMean() ? tr("sliding means") : tr("averaged scans"))
                  .arg(m.mean > 0 ? r.mean / m.mean : 0.0, 0, 'f', 2)
                  .arg(std::sqrt(meanScans()), 0, 'f', 2);
    } else {
      text += tr("<br><b>mean N=%1</b>: waiting for %1 scans").arg(meanScans());
    }
  }
  if (skipped_ > 0) {
    text += tr("<br><span style=\"color:#e0a83c\">%1 scans skipped (more than 128 between "
               "two redraws)</span>")
                .arg(skipped_);
  }
  summary_label_->setText(text);
}

void SensorQualityPanel::redraw() {
  updateTexts();
  // Not shown (a closed dock, or a tab behind another, which Qt keeps "visible" but out of
  // sight): the texts stay current, the charts catch up when shown.
  if (!isVisible() || visibleRegion().isEmpty()) return;
  // The last kChartSeconds of both series, in mm.
  const double t_end = raw_.empty() ? 0.0 : raw_.back().t;
  const double t_from = std::max(0.0, t_end - kChartSeconds);
  double y_max = 0.0;
  const auto points = [&](const std::vector<Point>& series) {
    QVector<QPointF> v;
    const auto begin = std::lower_bound(series.begin(), series.end(), t_from,
                                        [](const Point& p, double t) { return p.t < t; });
    v.reserve(static_cast<int>(series.end() - begin));
    for (auto it = begin; it != series.end(); ++it) {
      v.append(QPointF(it->t, it->rmse * 1000.0));
      y_max = std::max(y_max, it->rmse * 1000.0);
    }
    return v;
  };
  raw_line_->replace(points(raw_));
  mean_line_->replace(points(mean_));
  setNiceRange(rmse_x_, t_from, std::max(t_from + 10.0, t_end));
  setNiceRange(rmse_y_, 0.0, niceCeil(std::max(10.0, y_max * 1.1)));
  redrawProfile();
}

void SensorQualityPanel::redrawProfile() {
  const double a0 = options_.sector_start_deg, a1 = options_.sector_end_deg;
  setNiceRange(profile_x_, a0, std::max(a1, a0 + 1.0));
  profile_zero_->replace(QVector<QPointF>{QPointF(a0, 0.0), QPointF(a1, 0.0)});
  double extent = 0.0;
  const auto errors = [&](const LaserScan& scan) {
    QVector<QPointF> v;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const double deg =
          radToDeg(static_cast<double>(scan.angle_min) +
                   static_cast<double>(scan.angle_increment) * static_cast<double>(i)) +
          kDeviceAhead;
      if (deg < a0 - 1e-3 || deg > a1 + 1e-3) continue;
      if (scan.ranges[i] <= 0.0f || !scan.valid(i)) continue;
      const double e =
          (scan.ranges[i] * std::sin(degToRad(deg)) - options_.known_distance) * 1000.0;
      extent = std::max(extent, std::abs(e));
      v.append(QPointF(deg, e));
    }
    return v;
  };
  profile_raw_->replace(current_ ? errors(*current_) : QVector<QPointF>());
  profile_mean_->replace(current_mean_ ? errors(*current_mean_) : QVector<QPointF>());
  const double y = niceCeil(std::max(20.0, std::min(extent * 1.1, 2000.0)));
  setNiceRange(profile_y_, -y, y);
  if (!current_) {
    current_label_->setText(tr("No scan yet."));
  } else {
    QString t = tr("This scan: raw RMSE %1 mm").arg(current_raw_rmse_ * 1000.0, 0, 'f', 2);
    if (current_mean_ && !std::isnan(current_mean_rmse_)) {
      t += tr(", mean of the last %1 scans %2 mm")
               .arg(live_filter_->windowSize())
               .arg(current_mean_rmse_ * 1000.0, 0, 'f', 2);
    }
    current_label_->setText(t);
  }
}

}  // namespace lidarmap::app
