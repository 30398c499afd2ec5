// MainWindow's Messages dock: where errors from the sensor, files and the engine go, with what
// to do about them, and the status bar's badge that counts the ones not yet seen.

#include <QAction>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QMenu>
#include <QMenuBar>
#include <QProgressBar>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>
#include <cctype>

#include "elided_label.h"
#include "main_window.h"
#include "map_view.h"
#include "measure_panel.h"
#include "message_panel.h"
#include "scan_view.h"

namespace lidarmap::app {

namespace {

constexpr qint64 kRejectedReportMs = 5000;  // rejected telegrams: one report per 5 s at most

// The message without its numbers, so that "no scan for 2012 ms" and "no scan for 2047 ms" count
// as one entry repeated.
QString withoutDigits(const QString& text) {
  QString out;
  for (QChar c : text)
    if (!c.isDigit()) out += c;
  return out;
}

}  // namespace

void MainWindow::createMessagesDock() {
  messages_dock_ = new QDockWidget(tr("Messages"), this);
  messages_dock_->setObjectName(QStringLiteral("messagesDock"));
  messages_dock_->setAllowedAreas(Qt::AllDockWidgetAreas);
  messages_dock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                              QDockWidget::DockWidgetClosable);
  message_panel_ = new MessagePanel(messages_dock_);
  message_panel_->setObjectName(QStringLiteral("messagePanel"));
  message_panel_->setMinimumHeight(150);
  messages_dock_->setWidget(message_panel_);
  // Under the map only: the docks on the right reach down to the status bar.
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  addDockWidget(Qt::BottomDockWidgetArea, messages_dock_);
  messages_dock_->hide();  // until there is something to say
  QAction* show = messages_dock_->toggleViewAction();
  show->setText(tr("Messa&ges Panel"));
  show->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_G));
  if (QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"))) view->addAction(show);

  // The badge: errors and warnings not yet seen; a click shows the dock.
  message_badge_ = new QToolButton(statusBar());
  message_badge_->setObjectName(QStringLiteral("messageBadge"));
  message_badge_->setAutoRaise(true);
  message_badge_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  message_badge_->setIconSize(QSize(14, 14));
  message_badge_->setToolTip(tr("Messages not yet seen: click to show them"));
  message_badge_->setVisible(false);
  statusBar()->addPermanentWidget(message_badge_);
  connect(message_badge_, &QToolButton::clicked, this, [this] { showMessagesDock(); });
  connect(message_panel_, &MessagePanel::unseenChanged, this, [this](int errors, int warnings) {
    if (errors + warnings == 0) {
      message_badge_->setVisible(false);
      return;
    }
    const MessageSeverity worst = errors > 0 ? MessageSeverity::kError : MessageSeverity::kWarning;
    message_badge_->setIcon(MessagePanel::severityIcon(worst));
    QStringList parts;
    if (errors > 0) parts << (errors == 1 ? tr("1 error") : tr("%1 errors").arg(errors));
    if (warnings > 0) parts << (warnings == 1 ? tr("1 warning") : tr("%1 warnings").arg(warnings));
    message_badge_->setText(parts.join(QStringLiteral(", ")));
    message_badge_->setStyleSheet(QStringLiteral("QToolButton { color: %1; font-weight: bold; }")
                                      .arg(MessagePanel::severityColour(worst).name()));
    message_badge_->setVisible(true);
  });
  // What the dock shows is seen: when it appears, and what arrives while it is in view.
  connect(messages_dock_, &QDockWidget::visibilityChanged, message_panel_, [this](bool visible) {
    if (visible) message_panel_->markSeen();
  });
  connect(message_panel_, &MessagePanel::posted, this, [this] {
    if (messages_dock_->isVisible() && !messages_dock_->visibleRegion().isEmpty())
      message_panel_->markSeen();
  });

  // What the worker reports.
  connect(worker_, &MappingWorker::openFailed, this, &MainWindow::onOpenFailed);
  connect(worker_, &MappingWorker::sourceWarning, this, [this](const QString& message) {
    postMessage(MessageSeverity::kWarning, tr("Recording"), message);
  });
  connect(worker_, &MappingWorker::optionsRejected, this, [this](const QString& message) {
    postMessage(MessageSeverity::kError, tr("Mapping"), message);
  });
  connect(worker_, &MappingWorker::staticMapWarning, this,
          [this](const QString& yaml_path, const QString& message) {
            const QString hint =
                message.contains(QStringLiteral("thresh"))
                    ? tr("The map is in use as loaded. If it was saved by map_saver, set "
                         "free_thresh to 0.196 and occupied_thresh to 0.65 in its YAML (the "
                         "map_server defaults) and import it again.")
                    : tr("The map is in use as loaded; check in the map view that walls and "
                         "free space look right.");
            postMessage(MessageSeverity::kWarning, tr("Import"),
                        tr("%1: %2").arg(QDir::toNativeSeparators(yaml_path), message), hint);
          });
  connect(measure_panel_, &MeasurePanel::exported, this,
          [this](const QString&, bool ok, const QString& message) {
            if (!ok) postMessage(MessageSeverity::kError, tr("Export"), message);
          });
  connect(worker_, &MappingWorker::sensorApplied, this,
          [this](bool ok, const QString& message, bool) {
            if (!ok) postMessage(MessageSeverity::kError, tr("Sensor"), message);
          });
}

void MainWindow::postMessage(MessageSeverity severity, const QString& source, const QString& text,
                             const QString& hint, const QString& key) {
  const bool is_new = message_panel_->post(severity, source, text, hint, key);
  if (severity == MessageSeverity::kError && is_new) showMessagesDock();
}

void MainWindow::showMessagesDock() {
  if (!messages_dock_->isVisible()) {
    messages_dock_->show();
    // Room for three or four entries with their hints (the map keeps the most), once the dock
    // is in the layout.
    if (!messages_dock_->isFloating()) {
      QTimer::singleShot(0, this, [this] {
        if (messages_dock_->height() < 230) resizeDocks({messages_dock_}, {230}, Qt::Vertical);
      });
    }
  }
  messages_dock_->raise();
  message_panel_->markSeen();
}

QString MainWindow::requestedSourceName() const {
  return requested_recording_ ? tr("Recording") : tr("Sensor");
}

void MainWindow::onOpenFailed(const QString& path, const QString& message) {
  connecting_ = false;
  progress_action_->setVisible(false);
  cancel_open_action_->setVisible(false);
  postMessage(MessageSeverity::kError, tr("Recording"),
              tr("Could not open %1: %2 The source open before goes on.")
                  .arg(QFileInfo(path).fileName(),
                       message.endsWith(QLatin1Char('.')) ? message : message + QLatin1Char('.')),
              hintFor(QStringLiteral("Recording"), message));
  source_box_->setEditText(source_text_before_);  // what goes on, not what failed
  if (snapshot_) updateStatus(*snapshot_);
  updateConnectionUi();
  updateMapBanner();
}

void MainWindow::cancelOpen() {
  if (!connecting_ || !requested_recording_) return;
  worker_->newRequest();  // the reading sees it and stops; the source open before goes on
  connecting_ = false;
  progress_action_->setVisible(false);
  cancel_open_action_->setVisible(false);
  const QString name = QFileInfo(requested_path_).fileName();
  postMessage(MessageSeverity::kInfo, tr("Recording"), tr("Opening %1 cancelled.").arg(name),
              source_open_ ? tr("Nothing changed: the source open before goes on.")
                           : tr("Nothing changed; open it again when you need it."));
  if (source_open_ && snapshot_) {
    source_box_->setEditText(source_text_before_);
    updateStatus(*snapshot_);
  } else {
    setStateLabel("disconnected", false, tr("disconnected"));
    source_label_->setFullText(QString());
    scan_view_->setPlaceholderText(tr("Disconnected \u2014 connect a source"));
    map_view_->setPlaceholderText(
        tr("No map yet \u2014 connect a source or open a recording (Ctrl+O)"));
  }
  updateConnectionUi();
  updateMapBanner();
}

void MainWindow::noteSourceStatus(const session::Snapshot& s) {
  const session::SourceStatus& st = s.source_status;
  if (!source_open_ || s.replay.active) return;  // a recording's problems come when it opens
  const QString device = QString::fromStdString(s.source);
  const bool trouble = st.state == "reconnecting" || st.state == "error";
  if (trouble && (st.state != reported_state_ || st.message != reported_message_)) {
    reported_state_ = st.state;
    reported_message_ = st.message;
    source_in_trouble_ = true;
    const QString message = st.message.empty() ? tr("the link failed (no reason given)")
                                               : QString::fromStdString(st.message);
    // "LMS100 at HOST:PORT" once: the connection errors name the address themselves.
    const QString address = device.section(QStringLiteral(" at "), 1);
    const QString who = !address.isEmpty() && message.contains(address)
                            ? device.section(QStringLiteral(" at "), 0, 0)
                            : device;
    const QString text = st.state == "error"
                             ? tr("%1: %2. The connection was given up.").arg(who, message)
                             : tr("%1: %2. Reconnecting\u2026").arg(who, message);
    postMessage(MessageSeverity::kError, tr("Sensor"), text,
                hintFor(QStringLiteral("Sensor"), message), withoutDigits(text));
  } else if (!trouble) {
    reported_state_ = st.state;  // a failure after this one is reported (and counted) again
    reported_message_.clear();
  }
  if (st.connected && source_in_trouble_) {
    source_in_trouble_ = false;
    postMessage(MessageSeverity::kInfo, tr("Sensor"),
                tr("%1: connected again, scans are coming in.").arg(device));
  }
  if (st.rejected > reported_rejected_ &&
      (!rejected_clock_.isValid() || rejected_clock_.elapsed() >= kRejectedReportMs)) {
    const uint64_t fresh = st.rejected - reported_rejected_;
    reported_rejected_ = st.rejected;
    rejected_clock_.start();
    QString text = (fresh == 1 ? tr("%1: 1 telegram could not be decoded and was skipped")
                               : tr("%1: %2 telegrams could not be decoded and were skipped")
                                     .arg(QStringLiteral("%1"))
                                     .arg(fresh))
                       .arg(device);
    text += tr(" (%1 since connecting)").arg(st.rejected);
    const QString last = QString::fromStdString(st.message);
    if (last.startsWith(QLatin1String("rejected"))) text += QStringLiteral(": ") + last;
    postMessage(MessageSeverity::kWarning, tr("Sensor"), text,
                problemHint(ProblemKind::kMalformedTelegrams, text), QStringLiteral("rejected"));
  }
}

}  // namespace lidarmap::app
