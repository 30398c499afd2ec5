#pragma once

#include <QElapsedTimer>
#include <QMainWindow>
#include <QString>
#include <QStringList>
#include <QThread>
#include <memory>
#include <vector>

#include "io/map_file.h"
#include "mapping_worker.h"
#include "message_hints.h"
#include "edit/map_edits.h"
#include "session/mapping_session.h"
#include "session/snapshot.h"
#include "session/source_spec.h"

class QAction;
class QComboBox;
class QDockWidget;
class QLabel;
class QMenu;
class QProgressBar;
class QToolBar;
class QToolButton;

namespace lidarmap::widgets {
class MapView;
class ScanView;
}  // namespace lidarmap::widgets

namespace lidarmap::app {

class ControlsPanel;
class CostmapPanel;
class SensorQualityPanel;
class ElidedLabel;
class MeasurePanel;
class MessagePanel;
class ReplayControls;
class SensorPanel;
class PointCloudPanel;

struct MainWindowOptions {
  // What the connection bar starts with: "built-in emulator", "HOST:PORT" of an LMS100 or
  // "file:PATH" of a recording.
  QString source = QString::fromLatin1(session::kBuiltinEmulatorName);
  QString world = QStringLiteral("lab");  // the emulator's world
  bool connect_at_start = true;
  // A recording to replay at start-up (instead of connecting to `source`); empty: none.
  QString open_recording;
  // Replay speed of recordings: 1 = real time, 0 = as fast as possible.
  double replay_speed = 1.0;
  // Ask before closing the window while recording (tests turn it off: the recording is then
  // stopped and closed without asking).
  bool confirm_close = true;
  // The INI file where the window keeps its geometry and dock layout, the recent recordings
  // and the last connection; empty: nothing is read or written (what tests get by default).
  // The program passes one in the user's configuration directory.
  QString settings_file;
  // Start with the last connection the settings remember instead of `source` and `world`.
  bool restore_last_connection = false;
  // Options of the mapping sessions (mapper options and all).
  session::SessionOptions session;
  // Makes the scan sources; empty = session::makeSource. Tests inject fakes here.
  MappingWorker::SourceFactory source_factory;
};

// The main window: the map being built in the centre (MapView), the live scan in a dock, a
// connection bar (source, emulator world, Connect/Disconnect, Open Recording, replay speed,
// Save Map) and the session's statistics in the status bar. It owns the mapping worker's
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
  widgets::MapView* mapView() const { return map_view_; }
  QDockWidget* scanDock() const { return scan_dock_; }
  QDockWidget* costmapDock() const { return costmap_dock_; }
  CostmapPanel* costmapPanel() const { return costmap_panel_; }
  QDockWidget* sensorQualityDock() const { return sensor_quality_dock_; }
  SensorQualityPanel* sensorQualityPanel() const { return sensor_quality_panel_; }
  QDockWidget* measureDock() const { return measure_dock_; }
  QDockWidget* controlsDock() const { return controls_dock_; }
  ControlsPanel* controlsPanel() const { return controls_panel_; }
  MeasurePanel* measurePanel() const { return measure_panel_; }
  QDockWidget* sensorDock() const { return sensor_dock_; }
  SensorPanel* sensorPanel() const { return sensor_panel_; }
  // Play/pause, step and seek of the recording being replayed (in the Replay toolbar, shown
  // while one is).
  ReplayControls* replayControls() const { return replay_controls_; }
  QToolBar* replayBar() const { return replay_bar_; }
  QDockWidget* pointCloudDock() const { return point_cloud_dock_; }
  // The Messages dock: errors and warnings from the sensor, files and mapping with what to do
  // (main_window_messages.cpp). It shows itself on a new error; the status bar's badge counts
  // the ones not yet seen and opens it.
  QDockWidget* messagesDock() const { return messages_dock_; }
  MessagePanel* messagePanel() const { return message_panel_; }
  QToolButton* messageBadge() const { return message_badge_; }
  PointCloudPanel* pointCloudPanel() const { return point_cloud_panel_; }
  // The status bar's texts, as the user sees them.
  QString stateText() const;
  QString sourceText() const;  // the whole text, also where the status bar shows it shortened
  QString statisticsText() const;
  QString mappingText() const;  // pose, map size, map updates, poor matches
  bool sourceOpen() const { return source_open_; }
  // The replay speed the toolbar shows (1 = real time, 0 = as fast as possible).
  double replaySpeed() const;
  // The answer to the last Save Map (empty before one).
  QString lastSaveMessage() const { return last_save_message_; }
  // Recording the live stream (File > Record): on between recordingStarted and
  // recordingStopped; the answer to the last recording.
  bool recording() const { return recording_; }
  QString recordingText() const;  // what the red indicator says
  QString lastRecordingMessage() const { return last_recording_message_; }
  // Recordings opened last, newest first (File > Recent), at most kMaxRecentFiles.
  static constexpr int kMaxRecentFiles = 8;
  QStringList recentFiles() const { return recent_files_; }
  // Writes geometry, dock state, recent files and the last connection to the settings file
  // (also done when the window closes). No-op without a settings file.
  void saveSettings() const;
  // Whether a dropped file would be opened as a recording (by its name: .mcap, .db3,
  // metadata.yaml, .bag, their .active, .log, .clf, .txt, .gfs).
  static bool looksLikeRecording(const QString& path);
  // The name File > Record writes: `path` with .mcap (MCAP, the default) or .bag (ROS 1) added
  // unless it has it.
  static QString withRecordingSuffix(const QString& path, bool ros1);

 public slots:
  // Parses `source` ("built-in emulator", "HOST:PORT" or "file:PATH") and asks the worker to
  // open it; the world applies to the emulator, the toolbar's speed to a recording. Returns false
  // (and tells the user) when the text is invalid.
  bool connectToSource(const QString& source, const QString& world);
  // Connect with what the connection bar says (the Connect button).
  void connectFromBar();
  void disconnectSource();
  // Stops reading the recording being opened (the toolbar's Cancel next to its progress); the
  // source open before goes on as it was.
  void cancelOpen();
  // Replays the recording (ROS 1 bag or CARMEN log) at `path` through the mapper, at the
  // toolbar's speed. What File > Open Recording does after its dialog.
  bool openRecording(const QString& path);
  // Sets the toolbar's replay speed and applies it to the recording being replayed.
  void setReplaySpeed(double speed);
  // Asks the worker to save the map as `yaml_path` (+ .pgm next to it); the answer comes as
  // mapSaved and in the status bar. What File > Save Map does after its dialog.
  void saveMapTo(const QString& yaml_path);
  // Forgets the map and the trajectory; mapping starts afresh from the next scan.
  void resetMap();
  // New inflation_radius (m) and cost_scaling_factor (1/m), queued to the worker; the costmap
  // shows them at its next update. What the Costmap dock's controls call.
  void setInflation(double inflation_radius, double cost_scaling_factor);
  // The recording being replayed: pause/play on, one scan, go to scan `index` (the map starts
  // afresh there). Queued to the worker.
  void setReplayPaused(bool paused);
  void stepReplay();
  void seekReplay(quint64 index);
  // Records the scans of the open source at `path` (PATH.active while it is written), as MCAP
  // for a name ending in .mcap, a ROS 1 bag for .bag; what File > Record does after its dialog.
  // Stop with stopRecording.
  void startRecording(const QString& path);
  void stopRecording();

  // File > Export and Import (main_window_export.cpp). Exports run off the GUI thread (a
  // progress dialog appears when one takes long); each answers with exportFinished, failures
  // also in a message box. `what`: "map", "costmap", "view", "measurements".
  // The map shown, cropped to its known cells plus a margin (as Save Map): trinary and raw as
  // PGM, scale as PNG (a PGM cannot mark unknown cells in scale mode).
  void exportMapTo(const QString& yaml_path, io::MapMode mode);
  // The costmap layers shown as <layer>.pgm/.yaml/.png into `directory`.
  void exportCostmapTo(const QString& directory);
  // A PNG of the map view as it is on screen.
  void exportViewTo(const QString& png_path);
  // Loads a map_server map as the costmap's static layer; answers with staticMapImported.
  void importStaticMap(const QString& yaml_path);

  // Map editing (main_window_edit.cpp). The edit list in force (over the raw map, kept through
  // Reset Map and Restart mapping); every change is a command on the Edit menu's undo stack.
  const edit::MapEdits& mapEdits() const { return edits_; }
  // Replaces the edit list (undoable).
  void setMapEdits(const edit::MapEdits& edits);
  // Sends `edits` to the session (what the undo commands do).
  void applyMapEdits(const edit::MapEdits& edits);
  bool saveEditsTo(const QString& path);
  bool openEditsFrom(const QString& path);
  // The navigation set (edit/nav_masks.h) of the edited map beside `yaml_path`, and the edits as
  // NAME.edits.yaml; answers with exportFinished ("navigation set"). Save Map writes the edits
  // beside the map the same way.
  void exportNavigationSetTo(const QString& yaml_path);

 signals:
  // The worker's answer to saveMapTo.
  void mapSaved(const QString& yaml_path, bool ok, const QString& message);
  void exportFinished(const QString& what, const QString& path, bool ok, const QString& message);
  void staticMapImported(const QString& yaml_path, bool ok, const QString& message);
  // A recording ended (or could not start).
  void recordingFinished(const QString& path, bool ok, const QString& message);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private slots:
  void onSnapshot(std::shared_ptr<const lidarmap::session::Snapshot> snapshot);
  void onSourceStarted(const QString& description);
  void onSourceFailed(const QString& message);
  void onSourceStopped();
  void onSourceTextChanged(const QString& text);
  void onOpenProgress(const QString& path, double fraction);
  void onMapSaved(const QString& yaml_path, bool ok, const QString& message, QSize cells,
                  double resolution);
  void onSpeedChosen(int index);
  void onSensorStatus(std::shared_ptr<const lidarmap::sensor::ClientStatus> status);
  void onRecordingStarted(const QString& path);
  void onRecordingProgress(quint64 scans, quint64 dropped);
  void onRecordingStopped(const QString& path, bool ok, const QString& message);
  void recordDialog();
  void onMapperChosen(int index);
  void openRecordingDialog();
  void saveMapDialog();
  void confirmResetMap();
  void saveScreenshot();
  void showAbout();

 private:
  void createActions();
  void createMenus();
  void createConnectionBar();
  void createScanDock();
  void createCostmapDock();
  void createSensorQualityDock();
  // The Controls dock: software filters, map resolution (with Restart mapping), footprint.
  void createControlsDock();
  void createMeasureDock();  // the Measurements dock, the Measure toolbar and the Edit menu
  void createPointCloudDock();  // the 3D View dock and File > Export > Point Cloud (PCD)
  void createExportMenu(QMenu* file);  // File > Export, File > Import (main_window_export.cpp)
  void createEditToolbar();            // the Edit Map toolbar (main_window_edit.cpp)
  void createEditFileActions(QMenu* file, QMenu* exp);
  void exportMapDialog(io::MapMode mode);
  void exportCostmapDialog();
  void exportViewDialog();
  void importStaticMapDialog();
  void onStaticMapImported(const QString& yaml_path, bool ok, const QString& message);
  void finishExport(const QString& what, const QString& path, const QString& error);
  // Adds an entry to the Messages dock (an empty hint is looked up, see message_hints.h); a new
  // error raises the dock.
  void postMessage(MessageSeverity severity, const QString& source, const QString& text,
                   const QString& hint = {}, const QString& key = {});
  void createMessagesDock();
  void showMessagesDock();  // shows and raises it; its messages count as seen
  void onOpenFailed(const QString& path, const QString& message);
  // Turns the source's state changes (connection refused, link lost, reconnecting, telegrams
  // that did not decode) into messages.
  void noteSourceStatus(const session::Snapshot& s);
  QString requestedSourceName() const;  // "Sensor" or "Recording", for the last request
  QString exportDirectory() const;
  void createSensorDock();
  void createReplayBar();
  void restoreSettings();
  void addRecentFile(const QString& path);
  void rebuildRecentMenu();
  void createStatusBar();
  void updateStatus(const session::Snapshot& s);
  void updateMapping(const session::Snapshot& s);
  void updateConnectionUi();
  void updateMapBanner();
  void requestConnect(const session::SourceSpec& spec);
  void setStateLabel(const std::string& state, bool connected, const QString& text);

  MainWindowOptions options_;
  QThread worker_thread_;
  MappingWorker* worker_ = nullptr;  // lives on worker_thread_, deleted when it finishes

  widgets::MapView* map_view_ = nullptr;
  widgets::ScanView* scan_view_ = nullptr;
  QDockWidget* scan_dock_ = nullptr;
  QDockWidget* costmap_dock_ = nullptr;
  CostmapPanel* costmap_panel_ = nullptr;
  QDockWidget* sensor_quality_dock_ = nullptr;
  SensorQualityPanel* sensor_quality_panel_ = nullptr;
  QDockWidget* measure_dock_ = nullptr;
  MeasurePanel* measure_panel_ = nullptr;
  QDockWidget* sensor_dock_ = nullptr;
  SensorPanel* sensor_panel_ = nullptr;
  QToolBar* replay_bar_ = nullptr;
  ReplayControls* replay_controls_ = nullptr;
  QDockWidget* controls_dock_ = nullptr;
  ControlsPanel* controls_panel_ = nullptr;
  QDockWidget* point_cloud_dock_ = nullptr;
  PointCloudPanel* point_cloud_panel_ = nullptr;
  QDockWidget* messages_dock_ = nullptr;
  MessagePanel* message_panel_ = nullptr;
  QToolButton* message_badge_ = nullptr;  // in the status bar
  QAction* cancel_open_action_ = nullptr;  // next to the reading progress
  bool requested_recording_ = false;       // the last connect request was a recording
  QString requested_path_;                 // its file
  QString source_text_before_;  // the connection bar's text before the last request
  std::string reported_state_;             // what noteSourceStatus last reported
  std::string reported_message_;
  uint64_t reported_rejected_ = 0;
  QElapsedTimer rejected_clock_;  // rejected telegrams are reported at most every few seconds
  bool source_in_trouble_ = false;  // reported a connection problem not yet resolved
  QComboBox* source_box_ = nullptr;
  QComboBox* world_box_ = nullptr;
  QComboBox* speed_box_ = nullptr;
  QComboBox* mapper_box_ = nullptr;  // Hector | particle filter
  QLabel* state_label_ = nullptr;
  ElidedLabel* source_label_ = nullptr;
  QProgressBar* progress_bar_ = nullptr;  // reading or replaying a recording (in the toolbar)
  QAction* progress_action_ = nullptr;    // shows and hides it
  QLabel* pose_label_ = nullptr;
  QLabel* map_label_ = nullptr;
  QLabel* mapper_label_ = nullptr;
  QLabel* rate_label_ = nullptr;
  QLabel* dropped_label_ = nullptr;
  QLabel* total_label_ = nullptr;

  QAction* connect_action_ = nullptr;
  QAction* disconnect_action_ = nullptr;
  QAction* open_action_ = nullptr;
  QAction* save_map_action_ = nullptr;
  QAction* record_action_ = nullptr;
  QAction* stop_record_action_ = nullptr;
  QLabel* recording_label_ = nullptr;
  bool recording_ = false;
  QString recording_path_;
  QString last_recording_message_;
  QElapsedTimer recording_clock_;
  quint64 recorded_scans_ = 0;
  QStringList recent_files_;
  QMenu* recent_menu_ = nullptr;
  QAction* reset_map_action_ = nullptr;
  QAction* screenshot_action_ = nullptr;
  QAction* quit_action_ = nullptr;
  QAction* fit_action_ = nullptr;
  QAction* zoom_in_action_ = nullptr;
  QAction* zoom_out_action_ = nullptr;
  QAction* grid_action_ = nullptr;
  QAction* path_action_ = nullptr;
  QAction* scan_fit_action_ = nullptr;
  QAction* rings_action_ = nullptr;
  QAction* fov_action_ = nullptr;
  QAction* band_action_ = nullptr;
  QAction* contour_action_ = nullptr;
  QAction* about_action_ = nullptr;
  QAction* about_qt_action_ = nullptr;

  std::shared_ptr<const session::Snapshot> snapshot_;
  edit::MapEdits edits_;
  std::shared_ptr<const LaserScan> shown_scan_;  // the scan the view shows (compared by identity)
  std::shared_ptr<const LaserScan> shown_mapped_scan_;  // ... and the mapper's (filtered) one
  std::shared_ptr<const session::MapImage> shown_map_;
  std::shared_ptr<const std::vector<Pose2D>> shown_trajectory_;
  std::shared_ptr<const session::CostmapImages> shown_costmap_;
  bool source_open_ = false;      // between sourceStarted and sourceStopped/sourceFailed
  bool connecting_ = false;       // a connect was requested and not yet answered
  bool replay_finished_ = false;  // the last source was a recording that played to its end
  QString state_text_;            // plain text of the state label
  QString last_save_message_;
  QString last_map_dir_;        // where the last map was saved (the dialog starts there)
  QElapsedTimer source_clock_;  // since the source opened
};

}  // namespace lidarmap::app
