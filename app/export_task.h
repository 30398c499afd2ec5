#pragma once

#include <QString>
#include <functional>

#include "common/progress.h"

class QWidget;

namespace lidarmap::app {

// A file export off the GUI thread, with a progress dialog (after half a second) whose Cancel
// stops it: `work` runs on the thread pool with a progress callback that returns false once
// Cancel was pressed; the engine's writers then remove their temporary files and write nothing.
// `done` runs on the GUI thread with the error text (empty on success) and whether the export
// was cancelled. The work holds its own copies of the data.
class ExportTask {
 public:
  using Work = std::function<Status(const ProgressCallback& progress)>;
  using Done = std::function<void(const QString& error, bool cancelled)>;

  static void run(QWidget* parent, const QString& what, Work work, Done done);

  // For tests: called on the export's thread with every progress report, before the dialog's
  // Cancel is looked at (e.g. to hold the export after its first chunk until the test has
  // pressed Cancel). Empty: none.
  using ProgressHook = std::function<void(const QString& what, double fraction)>;
  static void setProgressHook(ProgressHook hook);
};

}  // namespace lidarmap::app
