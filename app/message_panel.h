#pragma once

#include <QDateTime>
#include <QIcon>
#include <QString>
#include <QWidget>

#include "message_hints.h"

class QLabel;
class QListWidget;
class QPushButton;

namespace lidarmap::app {

// One entry of the Messages dock.
struct MessageEntry {
  QDateTime time;  // of the last occurrence
  MessageSeverity severity = MessageSeverity::kInfo;
  QString source;   // "Sensor", "Recording", "Export", "Import", "Map", "Mapping"
  QString text;     // what happened
  QString hint;     // what to do about it (may be empty)
  int repeats = 1;  // the same message again is counted, not listed again
};

// The Messages dock's contents: what went wrong (or is worth knowing) with the sensor, files and
// the engine, newest last, each with its time, severity, source and what to do about it. Entries
// can be copied (the selected ones, or all) and cleared. Counts the errors and warnings not yet
// seen (for the status bar's badge) until markSeen().
class MessagePanel : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kMaxEntries = 500;  // the oldest go first

  explicit MessagePanel(QWidget* parent = nullptr);

  // Adds a message; an empty `hint` is looked up in the hint table (message_hints). The same
  // severity, source and `key` (default: the text) as the newest entry updates that entry (its
  // text, time and repeat count) instead. Returns true for a new entry.
  bool post(MessageSeverity severity, const QString& source, const QString& text,
            const QString& hint = {}, const QString& key = {});

  int count() const;
  MessageEntry entry(int row) const;
  // The entries as plain text, one per line (and its hint indented below): the selected ones,
  // or all when none is selected.
  QString text(bool selected_only = true) const;
  int unseenErrors() const { return unseen_errors_; }
  int unseenWarnings() const { return unseen_warnings_; }

  static QIcon severityIcon(MessageSeverity severity);
  static QColor severityColour(MessageSeverity severity);

 public slots:
  void clear();
  // Copies text() to the clipboard.
  void copy();
  void markSeen();

 signals:
  void posted(lidarmap::app::MessageSeverity severity, bool is_new);
  void unseenChanged(int errors, int warnings);

 private:
  void updateSummary();

  QListWidget* list_ = nullptr;
  QLabel* summary_ = nullptr;
  QPushButton* copy_button_ = nullptr;
  QPushButton* clear_button_ = nullptr;
  int unseen_errors_ = 0;
  int unseen_warnings_ = 0;
};

}  // namespace lidarmap::app
