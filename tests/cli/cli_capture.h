#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace lidarmap::cli {

// Runs a CLI command (runMap, runRecord, ...) with its stdout captured into `out`, and its stderr
// after it when `with_stderr`. An exception (UsageError) goes through with the capture ended.
template <typename F>
int captured(F&& command, const std::vector<std::string>& args, std::string* out = nullptr,
             bool with_stderr = false) {
  ::testing::internal::CaptureStdout();
  if (with_stderr) ::testing::internal::CaptureStderr();
  int rc = -1;
  try {
    rc = command(args);
  } catch (...) {
    ::testing::internal::GetCapturedStdout();
    if (with_stderr) ::testing::internal::GetCapturedStderr();
    throw;
  }
  std::string text = ::testing::internal::GetCapturedStdout();
  if (with_stderr) text += ::testing::internal::GetCapturedStderr();
  if (out) *out = text;
  return rc;
}

}  // namespace lidarmap::cli
