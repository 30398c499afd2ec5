#pragma once

#include <QMainWindow>
#include <QString>
#include <QThread>
#include <memory>

#include "mapping_worker.h"
#include "session/snapshot.h"
#include "session/source_spec.h"

class QAction;
class QComboBox;
class QLabel;

namespace lidarmap::widgets {
class ScanView;
}

namespace lidarmap::app {

struct MainWindowOptions {
  // What the connection bar starts with: "built-in emulator" or "HOST:PORT" of an LMS100.
  QString source = QString::fromLatin1(session::kBuiltinEmulatorName);
  QString world = QStringLiteral("lab");  // the emulator's world
  bool connect_at_start = true;
  // Makes the scan sources; empty = session::makeSource. Tests inject fakes here.
  MappingWorker::SourceFactory source_factory;
};

// The main window: a connection bar (source, emulator world, Connect/Disconnect), the scan view
// in the centre and the session statistics in the status bar. It owns the mapping worker's
// thread; it only paints and forwards commands, and learns everything from snapshots, so it
// never waits for the engine.
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(MainWindowOptions options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;  // stops the worker: quit(); wait()

  // The newest snapshot received from the worker (null before the first).
  std::shared_ptr<const session::Snapshot> lastSnapshot() const { return snapshot_; }
  widgets::ScanView* scanView() const { return scan_view_; }
  // The status bar's texts, as the user sees them.
  QString stateText() const;
  QString statisticsText() const;
  bool sourceOpen() const { return source_open_; }

 public slots:
  // Parses `source` ("built-in emulator" or "HOST:PORT") and asks the worker to open it; the
  // world applies to the emulator. Returns false (and tells the user) when the text is invalid.
  bool connectToSource(const QString& source, const QString& world);
  // Connect with what the connection bar says (the Connect button).
  void connectFromBar();
  void disconnectSource();

 private slots:
  void onSnapshot(std::shared_ptr<const lidarmap::session::Snapshot> snapshot);
  void onSourceStarted(const QString& description);
  void onSourceFailed(const QString& message);
  void onSourceStopped();
  void onSourceTextChanged(const QString& text);
  void saveScreenshot();
  void showAbout();

 private:
  void createActions();
  void createMenus();
  void createConnectionBar();
  void createStatusBar();
  void updateStatus(const session::Snapshot& s);
  void updateConnectionUi();

  MainWindowOptions options_;
  QThread worker_thread_;
  MappingWorker* worker_ = nullptr;  // lives on worker_thread_, deleted when it finishes

  widgets::ScanView* scan_view_ = nullptr;
  QComboBox* source_box_ = nullptr;
  QComboBox* world_box_ = nullptr;
  QLabel* state_label_ = nullptr;
  QLabel* source_label_ = nullptr;
  QLabel* rate_label_ = nullptr;
  QLabel* dropped_label_ = nullptr;
  QLabel* total_label_ = nullptr;

  QAction* connect_action_ = nullptr;
  QAction* disconnect_action_ = nullptr;
  QAction* screenshot_action_ = nullptr;
  QAction* quit_action_ = nullptr;
  QAction* fit_action_ = nullptr;
  QAction* zoom_in_action_ = nullptr;
  QAction* zoom_out_action_ = nullptr;
  QAction* rings_action_ = nullptr;
  QAction* fov_action_ = nullptr;
  QAction* band_action_ = nullptr;
  QAction* contour_action_ = nullptr;
  QAction* about_action_ = nullptr;
  QAction* about_qt_action_ = nullptr;

  std::shared_ptr<const session::Snapshot> snapshot_;
  std::shared_ptr<const LaserScan> shown_scan_;  // the scan the view shows (compared by identity)
  bool source_open_ = false;  // between sourceStarted and sourceStopped/sourceFailed
  bool connecting_ = false;   // a connect was requested and not yet answered
  QString state_text_;        // plain text of the state label
};

}  // namespace lidarmap::app
