#pragma once

#include <QString>

namespace lidarmap::app {

// How much a message in the Messages dock matters.
enum class MessageSeverity { kInfo, kWarning, kError };

// What went wrong, told from an error's text (the engine's messages name the cause). One table
// (message_hints.cpp) maps each kind to what the user can do about it; it knows no engine types.
enum class ProblemKind {
  kUnknown,
  kCancelled,
  // The sensor link
  kConnectionRefused,
  kConnectionTimedOut,
  kHostNotFound,
  kNetworkUnreachable,
  kLinkLost,
  kScannerSilent,
  kLoginRefused,
  kMalformedTelegrams,
  kConfigurationRejected,
  // Files
  kFileMissing,
  kPermissionDenied,
  kDiskFull,
  kReadOnlyFileSystem,
  kFolderMissing,
  // Recordings
  kRecordingTruncated,
  kRecordingSkippedRecords,
  kRecordingNoScans,
  kRecordingSeveralTopics,
  kRecordingUnreadable,
  kRecordingNotLive,
  // Maps, export and options
  kMapYamlInvalid,
  kMapImageInvalid,
  kNothingToExport,
  kInvalidOptions,
};

// The kind of problem `text` describes, coming from `source` (the Messages dock's source names:
// "Sensor", "Recording", "Export", "Import", "Mapping", ...). kUnknown when no rule matches.
ProblemKind classifyProblem(const QString& source, const QString& text);

// What to do about a problem of `kind`, one or two sentences; `text` (the error) supplies
// details such as the YAML key it names. Empty for kUnknown.
QString problemHint(ProblemKind kind, const QString& text);

// classifyProblem, then problemHint.
QString hintFor(const QString& source, const QString& text);

}  // namespace lidarmap::app
