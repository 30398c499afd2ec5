#include "compare_window.h"

#include "dark_chart.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <variant>

#include "map_view.h"
#include "slam/mapper_registry.h"

namespace lidarmap::app {

using QtCharts::QChart;
using QtCharts::QChartView;
using QtCharts::QLineSeries;
using QtCharts::QValueAxis;

namespace {

const QColor& kText = kChartText;
const QColor kTranslation(0x4f, 0xc3, 0xf7);
const QColor kRotation(0xff, 0xb7, 0x4d);
const QColor kError(0xe0, 0x5d, 0x5d);
const QColor kSideA(0x81, 0xc7, 0x84);
const QColor kSideB(0xf0, 0x62, 0x92);


QString sideName(int side) { return side == 0 ? QStringLiteral("A") : QStringLiteral("B"); }

// Whether the mapper `name` has the option `option` (the sides' particles and use_odometry
// fields set it where it has).
bool hasOption(const std::string& name, const std::string& option) {
  const slam::MapperType* t = slam::MapperRegistry::global().find(name);
  return t && t->defaults()->spec(option) != nullptr;
}

// The default of `option` in the first registered mapper that has it (the field's start value).
double defaultOf(const std::string& option, double otherwise) {
  for (const slam::MapperType* t : slam::MapperRegistry::global().types()) {
    const std::unique_ptr<slam::MapperOptions> o = t->defaults();
    if (const std::optional<slam::OptionValue> v = o->get(option))
      if (const double* x = std::get_if<double>(&*v)) return *x;
  }
  return otherwise;
}

QValueAxis* makeAxis(QChart* chart, Qt::Alignment where, const QString& title,
                     const QColor& colour) {
  QValueAxis* a = darkAxis(chart, where, QStringLiteral("%.3g"));
  a->setTitleText(title);
  a->setTitleBrush(colour);
  return a;
}


QTableWidgetItem* cell(const QString& text) {
  auto* it = new QTableWidgetItem(text);
  it->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
  return it;
}

// The relation table: two rows (A, B) per kind and two for all kinds together.
constexpr int kRelationRows = 2 * (static_cast<int>(slam::kRelationKindCount) + 1);

QString relationKindTitle(std::size_t kind_index) {
  if (kind_index == slam::kRelationKindCount) return QObject::tr("all");
  return QString::fromLatin1(slam::relationKindName(slam::kAllRelationKinds[kind_index]));
}

QString relationKindTip(std::size_t kind_index, const slam::RelationOptions& o) {
  if (kind_index == slam::kRelationKindCount) return QObject::tr("Every relation together");
  switch (slam::kAllRelationKinds[kind_index]) {
    case slam::RelationKind::kConsecutive:
      return QObject::tr("Poses %1 s apart, one relation after the other: local tracking")
          .arg(o.step, 0, 'g', 3);
    case slam::RelationKind::kRandom:
      return QObject::tr(
                 "Pairs of scans drawn uniformly over the run (seed %1): drift over "
                 "every separation")
          .arg(o.seed);
    case slam::RelationKind::kRevisit:
      return QObject::tr(
                 "Pairs of scans within %1 m of each other and more than %2 s apart, "
                 "spread over the places the run comes back to: loop closure")
          .arg(o.revisit_radius, 0, 'g', 3)
          .arg(o.revisit_min_gap, 0, 'g', 3);
  }
  return {};
}

}  // namespace

CompareWindow::CompareWindow(QWidget* parent) : QWidget(parent, Qt::Window) {
  setObjectName(QStringLiteral("compareWindow"));
  setWindowTitle(tr("Compare Mappers"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(8, 8, 8, 8);

  // Recording.
  auto* rec_row = new QHBoxLayout;
  rec_row->addWidget(new QLabel(tr("Recording"), this));
  recording_ = new QLineEdit(this);
  recording_->setObjectName(QStringLiteral("compareRecording"));
  recording_->setPlaceholderText(
      tr("a ROS 2 (MCAP, SQLite) or ROS 1 bag or a CARMEN log (simulator bags carry ground truth)"));
  rec_row->addWidget(recording_, 1);
  auto* browse = new QPushButton(tr("Browse\u2026"), this);
  connect(browse, &QPushButton::clicked, this, &CompareWindow::browseRecording);
  rec_row->addWidget(browse);
  layout->addLayout(rec_row);

  // The two configurations, Run / Cancel and progress.
  auto* config_row = new QHBoxLayout;
  config_row->addWidget(createSide(0), 1);
  config_row->addWidget(createSide(1), 1);
  auto* run_box = new QVBoxLayout;
  run_button_ = new QPushButton(tr("&Run"), this);
  run_button_->setObjectName(QStringLiteral("compareRun"));
  run_button_->setDefault(true);
  connect(run_button_, &QPushButton::clicked, this, &CompareWindow::run);
  cancel_button_ = new QPushButton(tr("Cancel"), this);
  cancel_button_->setObjectName(QStringLiteral("compareCancel"));
  cancel_button_->setEnabled(false);
  connect(cancel_button_, &QPushButton::clicked, this, &CompareWindow::cancel);
  save_button_ = new QPushButton(tr("&Save Results\u2026"), this);
  save_button_->setObjectName(QStringLiteral("compareSave"));
  save_button_->setToolTip(
      tr("Both trajectories, the ground-truth relations (for slam_score.py) and the difference"));
  save_button_->setEnabled(false);
  connect(save_button_, &QPushButton::clicked, this, &CompareWindow::saveResultsDialog);
  run_box->addWidget(run_button_);
  run_box->addWidget(cancel_button_);
  run_box->addWidget(save_button_);
  for (int i = 0; i < 2; ++i) {
    auto* bar = new QProgressBar(this);
    bar->setObjectName(QStringLiteral("compareProgress%1").arg(sideName(i)));
    bar->setFormat(sideName(i) + QStringLiteral(": %p%"));
    bar->setRange(0, 1);
    bar->setValue(0);
    bar->setMinimumWidth(160);
    bars_[static_cast<std::size_t>(i)] = bar;
    run_box->addWidget(bar);
  }
  run_box->addStretch(1);
  config_row->addLayout(run_box);
  layout->addLayout(config_row);

  status_ = new QLabel(tr("Choose a recording and two configurations, then Run."), this);
  status_->setObjectName(QStringLiteral("compareStatus"));
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(status_);

  // Results: the maps side by side over the chart and the table.
  auto* vsplit = new QSplitter(Qt::Vertical, this);
  auto* maps = new QSplitter(Qt::Horizontal, vsplit);
  for (int i = 0; i < 2; ++i) {
    auto* box = new QWidget(maps);
    auto* v = new QVBoxLayout(box);
    v->setContentsMargins(0, 0, 0, 0);
    v->setSpacing(2);
    Side& s = sides_[static_cast<std::size_t>(i)];
    s.caption = new QLabel(sideName(i), box);
    s.caption->setObjectName(QStringLiteral("compareCaption%1").arg(sideName(i)));
    v->addWidget(s.caption);
    auto* view = new widgets::MapView(box);
    view->setObjectName(QStringLiteral("compareMap%1").arg(sideName(i)));
    view->setPlaceholderText(tr("Map %1 appears here after Run").arg(sideName(i)));
    view->setMinimumSize(300, 240);
    views_[static_cast<std::size_t>(i)] = view;
    v->addWidget(view, 1);
  }
  auto* bottom = new QSplitter(Qt::Horizontal, vsplit);
  auto* chart_box = new QWidget(bottom);
  auto* cv = new QVBoxLayout(chart_box);
  cv->setContentsMargins(0, 0, 0, 0);
  QChart* chart =
      darkChart(tr("Trajectory difference A \u2212 B (both aligned at their first pose)"),
                Qt::AlignRight);
  time_axis_ = makeAxis(chart, Qt::AlignBottom, tr("time (s)"), kText);
  translation_axis_ = makeAxis(chart, Qt::AlignLeft, tr("mm"), kTranslation);
  rotation_axis_ = makeAxis(chart, Qt::AlignRight, tr("\u00b0"), kRotation);
  translation_series_ = new QLineSeries(chart);
  translation_series_->setName(tr("translation (mm)"));
  translation_series_->setPen(QPen(kTranslation, 1.5));
  rotation_series_ = new QLineSeries(chart);
  rotation_series_->setName(tr("rotation (\u00b0)"));
  rotation_series_->setPen(QPen(kRotation, 1.2));
  chart->addSeries(translation_series_);
  chart->addSeries(rotation_series_);
  translation_series_->attachAxis(time_axis_);
  translation_series_->attachAxis(translation_axis_);
  rotation_series_->attachAxis(time_axis_);
  rotation_series_->attachAxis(rotation_axis_);
  chart_view_ = new QChartView(chart, chart_box);
  chart_view_->setObjectName(QStringLiteral("compareDifferenceChart"));
  chart_view_->setRenderHint(QPainter::Antialiasing);
  chart_view_->setMinimumSize(360, 160);
  cv->addWidget(chart_view_, 1);

  // Each one's error against the ground truth, per relation (at the relation's end).
  QChart* errors =
      darkChart(tr("Error against the ground truth per consecutive relation"), Qt::AlignRight);
  error_time_axis_ = makeAxis(errors, Qt::AlignBottom, tr("time (s)"), kText);
  error_axis_ = makeAxis(errors, Qt::AlignLeft, tr("mm"), kText);
  for (int i = 0; i < 2; ++i) {
    auto* series = new QLineSeries(errors);
    series->setName(sideName(i));
    series->setPen(QPen(i == 0 ? kSideA : kSideB, 1.5));
    series->setPointsVisible(true);
    errors->addSeries(series);
    series->attachAxis(error_time_axis_);
    series->attachAxis(error_axis_);
    error_series_[static_cast<std::size_t>(i)] = series;
  }
  error_chart_view_ = new QChartView(errors, chart_box);
  error_chart_view_->setObjectName(QStringLiteral("compareErrorChart"));
  error_chart_view_->setRenderHint(QPainter::Antialiasing);
  error_chart_view_->setMinimumSize(360, 160);
  cv->addWidget(error_chart_view_, 1);
  difference_label_ = new QLabel(chart_box);
  difference_label_->setObjectName(QStringLiteral("compareDifferenceSummary"));
  cv->addWidget(difference_label_);

  // Right of the charts: the relation errors over the other figures.
  auto* figures_box = new QWidget(bottom);
  auto* fv = new QVBoxLayout(figures_box);
  fv->setContentsMargins(0, 0, 0, 0);
  fv->setSpacing(4);
  relation_table_ = new QTableWidget(kRelationRows, 6, figures_box);
  relation_table_->setObjectName(QStringLiteral("compareRelationErrors"));
  relation_table_->setHorizontalHeaderLabels({tr("Relations"), tr("Run"), tr("Mean trans. (mm)"),
                                              tr("Max trans. (mm)"), tr("Mean rot. (\u00b0)"),
                                              tr("Matched")});
  const QStringList header_tips = {
      tr("Kuemmerle relations between ground-truth poses (Kuemmerle et al. 2009)"),
      tr("Configuration A or B"),
      tr("Mean translational error (mm)"),
      tr("Largest translational error (mm)"),
      tr("Mean rotational error (degrees)"),
      tr("Relations whose both stamps found a pose, of those given")};
  for (int c = 0; c < header_tips.size(); ++c)
    relation_table_->horizontalHeaderItem(c)->setToolTip(header_tips[c]);
  relation_table_->verticalHeader()->hide();
  relation_table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  relation_table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  relation_table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
  relation_table_->horizontalHeader()->setSectionResizeMode(5, QHeaderView::ResizeToContents);
  relation_table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  relation_table_->setWordWrap(false);
  relation_table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  relation_table_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  fillRelationTable(session::CompareResult{});  // the rows' names before the first run
  fv->addWidget(relation_table_);

  table_ = new QTableWidget(0, 2, figures_box);
  table_->setObjectName(QStringLiteral("compareFigures"));
  table_->setHorizontalHeaderLabels({sideName(0), sideName(1)});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setWordWrap(false);
  table_->setMinimumWidth(440);
  fv->addWidget(table_, 1);
  bottom->addWidget(chart_box);
  bottom->addWidget(figures_box);
  bottom->setStretchFactor(0, 1);
  bottom->setStretchFactor(1, 1);
  vsplit->addWidget(maps);
  vsplit->addWidget(bottom);
  vsplit->setStretchFactor(0, 1);
  vsplit->setStretchFactor(1, 1);
  // The figures below need ~370 px (the relation table and every row of the other one); the
  // maps get the rest of the default height.
  vsplit->setSizes({290, 380});
  layout->addWidget(vsplit, 1);

  poll_ = new QTimer(this);
  poll_->setInterval(100);
  connect(poll_, &QTimer::timeout, this, &CompareWindow::pollProgress);

  setConfiguration(0, "hector");
  setConfiguration(1, "odometry");
  resize(1280, 960);
}

CompareWindow::~CompareWindow() {
  if (run_) run_->cancel();
  run_.reset();  // joins its threads; a queued finish for this window is dropped with it
}

QWidget* CompareWindow::createSide(int side) {
  Side& s = sides_[static_cast<std::size_t>(side)];
  auto* box = new QGroupBox(tr("Configuration %1").arg(sideName(side)), this);
  auto* form = new QFormLayout(box);
  s.mapper = new QComboBox(box);
  s.mapper->setObjectName(QStringLiteral("compareMapper%1").arg(sideName(side)));
  for (const slam::MapperType* t : slam::MapperRegistry::global().types()) {
    s.mapper->addItem(QStringLiteral("%1 (%2)").arg(QString::fromStdString(t->title),
                                                    QString::fromStdString(t->name)),
                      QString::fromStdString(t->name));
    s.mapper->setItemData(s.mapper->count() - 1, QString::fromStdString(t->description),
                          Qt::ToolTipRole);
  }
  connect(s.mapper, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this, side] { mapperChanged(side); });
  form->addRow(tr("Mapper"), s.mapper);
  auto* file_row = new QHBoxLayout;
  s.options = new QLineEdit(box);
  s.options->setObjectName(QStringLiteral("compareOptions%1").arg(sideName(side)));
  s.options->setPlaceholderText(tr("defaults (or an options .yaml)"));
  s.options->setClearButtonEnabled(true);
  connect(s.options, &QLineEdit::editingFinished, this, [this, side] { optionsFileChosen(side); });
  file_row->addWidget(s.options, 1);
  auto* browse = new QToolButton(box);
  browse->setText(QStringLiteral("\u2026"));
  browse->setToolTip(
      tr("Choose an options file (hector_mapping, gmapping or laser_scan_matcher names)"));
  connect(browse, &QToolButton::clicked, this, [this, side] { browseOptions(side); });
  file_row->addWidget(browse);
  form->addRow(tr("Options file"), file_row);
  s.resolution = new QDoubleSpinBox(box);
  s.resolution->setObjectName(QStringLiteral("compareResolution%1").arg(sideName(side)));
  s.resolution->setRange(0.02, 0.2);
  s.resolution->setDecimals(3);
  s.resolution->setSingleStep(0.01);
  s.resolution->setSuffix(tr(" m"));
  s.resolution->setValue(0.05);
  form->addRow(tr("Map resolution"), s.resolution);
  s.particles = new QSpinBox(box);
  s.particles->setObjectName(QStringLiteral("compareParticles%1").arg(sideName(side)));
  s.particles->setRange(1, 1000);
  s.particles->setValue(static_cast<int>(defaultOf("particles", 30)));
  form->addRow(tr("Particles"), s.particles);
  s.use_odometry = new QCheckBox(tr("Use the recording's odometry as the prior"), box);
  s.use_odometry->setObjectName(QStringLiteral("compareUseOdometry%1").arg(sideName(side)));
  form->addRow(QString(), s.use_odometry);
  return box;
}

void CompareWindow::setRecordingPath(const QString& path) { recording_->setText(path); }

QString CompareWindow::recordingPath() const { return recording_->text().trimmed(); }

void CompareWindow::setConfiguration(int side, const std::string& mapper,
                                     const QString& options_path, double resolution,
                                     bool use_odometry) {
  Side& s = sides_[static_cast<std::size_t>(side)];
  s.mapper->setCurrentIndex(s.mapper->findData(QString::fromStdString(mapper)));
  s.options->setText(options_path);
  s.resolution->setValue(resolution);
  s.use_odometry->setChecked(use_odometry);
  if (!options_path.isEmpty()) optionsFileChosen(side);  // the file's values replace the arguments
  mapperChanged(side);
}

std::string CompareWindow::mapperName(int side) const {
  return sides_[static_cast<std::size_t>(side)].mapper->currentData().toString().toStdString();
}

void CompareWindow::mapperChanged(int side) {
  Side& s = sides_[static_cast<std::size_t>(side)];
  s.particles->setEnabled(hasOption(mapperName(side), "particles"));
  s.use_odometry->setEnabled(hasOption(mapperName(side), "use_odometry"));
}

void CompareWindow::browseRecording() {
  const QString start =
      recordingPath().isEmpty() ? QDir::homePath() : QFileInfo(recordingPath()).absolutePath();
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Recording to Compare"), start,
      tr("Recordings (*.mcap *.db3 metadata.yaml *.bag *.bag.active *.log *.clf *.txt *.gfs);;All files (*)"));
  if (!path.isEmpty()) setRecordingPath(path);
}

void CompareWindow::browseOptions(int side) {
  const QString path =
      QFileDialog::getOpenFileName(this, tr("Options for %1").arg(sideName(side)), QDir::homePath(),
                                   tr("YAML (*.yaml *.yml);;All files (*)"));
  if (path.isEmpty()) return;
  sides_[static_cast<std::size_t>(side)].options->setText(path);
  optionsFileChosen(side);
}

void CompareWindow::optionsFileChosen(int side) {
  Side& s = sides_[static_cast<std::size_t>(side)];
  const QString path = s.options->text().trimmed();
  if (path.isEmpty()) return;
  const Result<slam::MapperConfig> c =
      slam::MapperRegistry::global().load(mapperName(side), path.toStdString());
  if (!c) {
    showError(tr("%1: %2").arg(sideName(side), QString::fromStdString(c.error())));
    return;
  }
  const slam::MapperOptions& o = c->options();
  s.resolution->setValue(o.resolution());
  if (const auto v = o.get("particles"))
    s.particles->setValue(static_cast<int>(std::get<double>(*v)));
  if (const auto v = o.get("use_odometry")) s.use_odometry->setChecked(std::get<double>(*v) != 0.0);
}

Result<session::CompareConfig> CompareWindow::configuration(int side) const {
  using R = Result<session::CompareConfig>;
  const Side& s = sides_[static_cast<std::size_t>(side)];
  Result<slam::MapperConfig> loaded = slam::MapperRegistry::global().load(
      mapperName(side), s.options->text().trimmed().toStdString());
  if (!loaded) return R::failure(sideName(side).toStdString() + ": " + loaded.error());
  session::CompareConfig c;
  c.mapper = std::move(loaded).value();
  slam::MapperOptions& o = c.mapper.options();
  o.setResolution(s.resolution->value());
  // The fields a mapper has no option for are disabled (mapperChanged) and left out.
  if (o.spec("particles")) o.set("particles", static_cast<double>(s.particles->value()));
  bool odometry = false;
  if (o.spec("use_odometry")) {
    odometry = s.use_odometry->isChecked();
    o.set("use_odometry", odometry ? 1.0 : 0.0);
  }
  // "A: hector 0.05 m +odom": tells two option sets of one mapper apart in the table's header.
  c.label = QStringLiteral("%1: %2 %3 m%4")
                .arg(sideName(side), QString::fromStdString(c.mapper.name()))
                .arg(o.resolution(), 0, 'g', 3)
                .arg(odometry ? QStringLiteral(" +odom") : QString())
                .toStdString();
  return c;
}

bool CompareWindow::run() {
  if (running()) return false;
  const QString path = recordingPath();
  if (path.isEmpty()) {
    showError(tr("Choose a recording to compare the mappers on."));
    return false;
  }
  session::CompareOptions o;
  o.relations = relation_options_;
  for (int i = 0; i < 2; ++i) {
    auto c = configuration(i);
    if (!c) {
      showError(QString::fromStdString(c.error()));
      return false;
    }
    o.configs[static_cast<std::size_t>(i)] = std::move(c).value();
  }
  if (Status v = session::validate(o); !v) {
    showError(QString::fromStdString(v.error()));
    return false;
  }
  error_text_.clear();
  result_.reset();
  // The last comparison's figures go: nothing shown may belong to another run.
  for (widgets::MapView* v : views_) v->clear();
  for (int i = 0; i < 2; ++i) sides_[static_cast<std::size_t>(i)].caption->setText(sideName(i));
  translation_series_->clear();
  rotation_series_->clear();
  for (QLineSeries* e : error_series_) e->clear();
  difference_label_->clear();
  fillRelationTable(session::CompareResult{});
  table_->setRowCount(0);
  run_ = std::make_unique<session::CompareRun>(path.toStdString(), o);
  finished_ = false;
  setRunning(true);
  status_->setStyleSheet(QString());
  status_->setText(tr("Reading %1\u2026").arg(QFileInfo(path).fileName()));
  session::CompareRun* r = run_.get();
  run_->start([this, r] {
    // On the run's thread: hand the end over to the GUI thread.
    QMetaObject::invokeMethod(
        this,
        [this, r] {
          if (run_.get() == r) onRunFinished();
        },
        Qt::QueuedConnection);
  });
  poll_->start();
  return true;
}

void CompareWindow::saveResultsDialog() {
  const QString dir =
      QFileDialog::getExistingDirectory(this, tr("Save Comparison Into"), QDir::homePath());
  if (!dir.isEmpty()) saveResultsTo(dir);
}

bool CompareWindow::saveResultsTo(const QString& directory) {
  if (!result_) {
    showError(tr("Nothing to save yet: run a comparison first."));
    return false;
  }
  if (Status s = session::saveCompareResult(*result_, directory.toStdString()); !s) {
    showError(tr("Cannot save the comparison: %1").arg(QString::fromStdString(s.error())));
    return false;
  }
  error_text_.clear();
  status_->setStyleSheet(QString());
  QString relations;
  if (result_->has_ground_truth) {
    relations = QStringLiteral(", relations.txt");
    for (slam::RelationKind k : slam::kAllRelationKinds) {
      if (result_->relation_options.has(k))
        relations += QStringLiteral(", relations.%1.txt").arg(slam::relationKindName(k));
    }
  }
  status_->setText(tr("Saved trajectory_a.txt, trajectory_b.txt%1 and difference.txt to %2.")
                       .arg(relations, QDir::toNativeSeparators(directory)));
  return true;
}

void CompareWindow::cancel() {
  if (!running()) return;
  run_->cancel();
  status_->setText(tr("Cancelling\u2026"));
}

void CompareWindow::setRunning(bool on) {
  run_button_->setEnabled(!on);
  cancel_button_->setEnabled(on);
  save_button_->setEnabled(!on && result_);
  recording_->setEnabled(!on);
  for (Side& s : sides_) {
    s.mapper->setEnabled(!on);
    s.options->setEnabled(!on);
    s.resolution->setEnabled(!on);
    const std::string mapper = s.mapper->currentData().toString().toStdString();
    s.particles->setEnabled(!on && hasOption(mapper, "particles"));
    s.use_odometry->setEnabled(!on && hasOption(mapper, "use_odometry"));
  }
}

void CompareWindow::pollProgress() {
  if (!run_) return;
  for (int i = 0; i < 2; ++i) {
    const auto p = run_->progress(i);
    QProgressBar* bar = bars_[static_cast<std::size_t>(i)];
    if (p.total == 0) {
      bar->setRange(0, 0);  // reading the recording
    } else {
      bar->setRange(0, static_cast<int>(p.total));
      bar->setValue(static_cast<int>(p.done));
    }
  }
  const auto a = run_->progress(0), b = run_->progress(1);
  if (a.total > 0 && !run_->cancelRequested()) {
    status_->setText(tr("Mapping %1 scans: A %2, B %3\u2026").arg(a.total).arg(a.done).arg(b.done));
  }
}

void CompareWindow::onRunFinished() {
  poll_->stop();
  pollProgress();
  finished_ = true;
  setRunning(false);
  const Result<session::CompareResult>& r = run_->result();
  if (!r) {
    for (QProgressBar* bar : bars_) bar->setRange(0, 1), bar->setValue(0);
    showError(QString::fromStdString(r.error()));
    emit finished(false);
    return;
  }
  result_ = std::make_unique<session::CompareResult>(*r);
  save_button_->setEnabled(true);
  showResult(*result_);
  emit finished(true);
}

void CompareWindow::showError(const QString& text) {
  error_text_ = text;
  status_->setStyleSheet(QStringLiteral("color: %1;").arg(kError.name()));
  status_->setText(text);
}

QString CompareWindow::statusText() const { return status_->text(); }

void CompareWindow::showResult(const session::CompareResult& r) {
  for (int i = 0; i < 2; ++i) {
    const session::MapperRunResult& run = r.runs[static_cast<std::size_t>(i)];
    widgets::MapView* view = views_[static_cast<std::size_t>(i)];
    view->clear();
    view->setMap(run.map);
    auto traj = std::make_shared<std::vector<Pose2D>>();
    traj->reserve(run.trajectory.size());
    for (const auto& p : run.trajectory) traj->push_back(p.pose);
    if (!traj->empty()) view->setPose(traj->back());
    view->setTrajectory(std::move(traj));
    view->fit();
    sides_[static_cast<std::size_t>(i)].caption->setText(
        QStringLiteral("<b>%1</b> \u2014 %2")
            .arg(QString::fromStdString(run.label), QString::fromStdString(run.stats)));
  }

  QVector<QPointF> tr_points, rot_points;
  tr_points.reserve(static_cast<int>(r.difference.size()));
  rot_points.reserve(static_cast<int>(r.difference.size()));
  for (const auto& d : r.difference) {
    tr_points.append(QPointF(d.stamp, d.translation * 1000.0));
    rot_points.append(QPointF(d.stamp, radToDeg(d.rotation)));
  }
  translation_series_->replace(tr_points);
  rotation_series_->replace(rot_points);
  const double t_end = r.difference.empty() ? 1.0 : std::max(r.difference.back().stamp, 1e-3);
  time_axis_->setRange(0.0, t_end);
  error_time_axis_->setRange(0.0, t_end);
  double max_error_mm = 0.0;
  const double t0 = r.runs[0].trajectory.empty() ? 0.0 : r.runs[0].trajectory.front().stamp;
  for (int i = 0; i < 2; ++i) {
    QVector<QPointF> pts;
    const auto& e = r.runs[static_cast<std::size_t>(i)].error;
    if (e) {
      for (const auto& sample : e->of(slam::RelationKind::kConsecutive).samples) {
        pts.append(QPointF(sample.t2 - t0, sample.trans * 1000.0));
        max_error_mm = std::max(max_error_mm, sample.trans * 1000.0);
      }
    }
    error_series_[static_cast<std::size_t>(i)]->replace(pts);
    error_series_[static_cast<std::size_t>(i)]->setName(
        QString::fromStdString(r.runs[static_cast<std::size_t>(i)].label));
  }
  error_axis_->setRange(0.0, niceCeil(max_error_mm));
  error_chart_view_->chart()->setTitle(
      r.has_ground_truth
          ? tr("Error against the ground truth per consecutive relation (%1 s apart)")
                .arg(r.relation_options.step, 0, 'g', 3)
          : tr("Error against the ground truth: the recording has none"));
  translation_axis_->setRange(0.0, niceCeil(r.max_translation_difference * 1000.0));
  rotation_axis_->setRange(0.0, niceCeil(radToDeg(r.max_rotation_difference)));
  difference_label_->setText(tr("Difference over %1 scans: translation mean %2 mm, max %3 mm; "
                                "rotation mean %4\u00b0, max %5\u00b0")
                                 .arg(r.difference.size())
                                 .arg(r.mean_translation_difference * 1000.0, 0, 'f', 1)
                                 .arg(r.max_translation_difference * 1000.0, 0, 'f', 1)
                                 .arg(radToDeg(r.mean_rotation_difference), 0, 'f', 2)
                                 .arg(radToDeg(r.max_rotation_difference), 0, 'f', 2));
  fillRelationTable(r);
  fillTable(r);

  status_->setStyleSheet(QString());
  QString text =
      r.cancelled
          ? tr("Cancelled: the figures are of the scans mapped until then (A %1, B %2 of %3).")
                .arg(r.runs[0].scans)
                .arg(r.runs[1].scans)
                .arg(r.recording_scans)
          : tr("Mapped %1 scans of %2 with both configurations.")
                .arg(r.recording_scans)
                .arg(QFileInfo(QString::fromStdString(r.recording)).fileName());
  if (!r.has_ground_truth) {
    text += tr(" The recording has no ground truth: no errors to show.");
  } else {
    const slam::RelationOptions& ro = r.relation_options;
    auto count = [&r](slam::RelationKind k) {
      return static_cast<int>(slam::relationsOfKind(r.relations, k).size());
    };
    QStringList kinds;
    if (ro.has(slam::RelationKind::kConsecutive))
      kinds << tr("consecutive %1 (%2 s apart)")
                   .arg(count(slam::RelationKind::kConsecutive))
                   .arg(ro.step, 0, 'g', 3);
    if (ro.has(slam::RelationKind::kRandom))
      kinds << tr("random %1").arg(count(slam::RelationKind::kRandom));
    if (ro.has(slam::RelationKind::kRevisit)) {
      kinds << (r.revisit_stats.candidates == 0
                    ? tr("revisit none (the run never comes back within %1 m after more than %2 s)")
                          .arg(ro.revisit_radius, 0, 'g', 3)
                          .arg(ro.revisit_min_gap, 0, 'g', 3)
                    : tr("revisit %1 (at %2 places)")
                          .arg(count(slam::RelationKind::kRevisit))
                          .arg(r.revisit_stats.places));
    }
    text += tr(" Errors against the ground truth (Kuemmerle relations): %1.")
                .arg(kinds.join(QStringLiteral(", ")));
  }
  status_->setText(text);
}

void CompareWindow::fillRelationTable(const session::CompareResult& r) {
  QTableWidget* t = relation_table_;
  t->clearSpans();
  const slam::RelationOptions& ro = r.has_ground_truth ? r.relation_options : relation_options_;
  for (std::size_t k = 0; k <= slam::kRelationKindCount; ++k) {
    const bool all = k == slam::kRelationKindCount;
    const int row0 = relationRow(static_cast<int>(k), 0);
    QTableWidgetItem* kind = cell(relationKindTitle(k));
    kind->setToolTip(relationKindTip(k, ro));
    if (all) {
      QFont bold = kind->font();
      bold.setBold(true);
      kind->setFont(bold);
    }
    t->setItem(row0, 0, kind);
    t->setSpan(row0, 0, 2, 1);
    for (int side = 0; side < 2; ++side) {
      const int row = row0 + side;
      QTableWidgetItem* run = cell(sideName(side));
      run->setForeground(side == 0 ? kSideA : kSideB);
      t->setItem(row, 1, run);
      // Either four figures or one text across the four columns.
      QString note;
      const auto& error = r.runs[static_cast<std::size_t>(side)].error;
      const slam::RelationError* e = nullptr;
      if (!r.has_ground_truth) {
        note = r.recording.empty() ? QString() : tr("no ground truth");
      } else if (!all && !ro.has(slam::kAllRelationKinds[k])) {
        note = tr("not scored");
      } else if (!error) {
        note = tr("no relations");
      } else {
        e = all ? &error->all : &error->of(slam::kAllRelationKinds[k]);
        if (e->total == 0) {
          const bool revisit = !all && slam::kAllRelationKinds[k] == slam::RelationKind::kRevisit;
          note = revisit && r.revisit_stats.candidates == 0 ? tr("none: no place revisited")
                                                            : tr("no relations");
          e = nullptr;
        } else if (e->matched == 0) {
          note = tr("none of %1 matched").arg(e->total);
          e = nullptr;
        }
      }
      if (e) {
        auto number = [](double v, int decimals) {
          QTableWidgetItem* it = cell(QString::number(v, 'f', decimals));
          it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
          return it;
        };
        t->setItem(row, 2, number(e->trans_mean * 1000.0, 1));
        t->setItem(row, 3, number(e->trans_max * 1000.0, 1));
        t->setItem(row, 4, number(e->rot_mean, 3));
        QTableWidgetItem* n = cell(tr("%1 / %2").arg(e->matched).arg(e->total));
        n->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        t->setItem(row, 5, n);
        t->item(row, 2)->setToolTip(tr("\u00b1 %1 mm (std)").arg(e->trans_std * 1000.0, 0, 'f', 1));
        t->item(row, 4)->setToolTip(tr("\u00b1 %1\u00b0 (std), max %2\u00b0")
                                        .arg(e->rot_std, 0, 'f', 3)
                                        .arg(e->rot_max, 0, 'f', 3));
      } else {
        t->setItem(row, 2, cell(note));
        for (int c = 3; c < 6; ++c) t->setItem(row, c, cell(QString()));
        t->setSpan(row, 2, 1, 4);
      }
    }
  }
  // All rows in view, no scrolling: the table is as tall as its rows.
  t->resizeRowsToContents();
  int h = t->horizontalHeader()->height() + 2 * t->frameWidth();
  for (int row = 0; row < t->rowCount(); ++row) h += t->rowHeight(row);
  t->setFixedHeight(h);
}

void CompareWindow::fillTable(const session::CompareResult& r) {
  struct Row {
    QString name;
    std::array<QString, 2> values;
  };
  std::vector<Row> rows;
  auto add = [&rows](const QString& name, auto fn) {
    Row row{name, {fn(0), fn(1)}};
    rows.push_back(row);
  };
  const auto& runs = r.runs;
  add(tr("Scans"), [&](int i) { return QString::number(runs[i].scans); });
  add(tr("Scans per second"),
      [&](int i) { return QString::number(runs[i].scans_per_second, 'f', 0); });
  add(tr("Mapping time"), [&](int i) { return tr("%1 s").arg(runs[i].seconds, 0, 'f', 2); });
  add(tr("Map size"), [&](int i) {
    const auto& m = runs[i].map;
    if (!m || m->known.empty()) return tr("empty");
    return tr("%1 \u00d7 %2 cells").arg(m->known.width()).arg(m->known.height());
  });
  add(tr("Map extent"), [&](int i) {
    const auto& m = runs[i].map;
    if (!m || m->known.empty()) return tr("empty");
    return tr("%1 \u00d7 %2 m")
        .arg(m->known.width() * m->resolution, 0, 'f', 1)
        .arg(m->known.height() * m->resolution, 0, 'f', 1);
  });
  add(tr("Known / occupied cells"), [&](int i) {
    const auto& m = runs[i].map;
    return m ? tr("%1 / %2").arg(m->known_cells).arg(m->occupied_cells) : QString();
  });
  add(tr("Resolution"), [&](int i) {
    return runs[i].map ? tr("%1 m").arg(runs[i].map->resolution, 0, 'f', 3) : QString();
  });

  table_->setRowCount(static_cast<int>(rows.size()));
  QStringList names;
  for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
    names << rows[static_cast<std::size_t>(k)].name;
    for (int i = 0; i < 2; ++i)
      table_->setItem(k, i,
                      cell(rows[static_cast<std::size_t>(k)].values[static_cast<std::size_t>(i)]));
  }
  table_->setVerticalHeaderLabels(names);
  table_->setHorizontalHeaderLabels(
      {QString::fromStdString(runs[0].label), QString::fromStdString(runs[1].label)});
}

}  // namespace lidarmap::app
