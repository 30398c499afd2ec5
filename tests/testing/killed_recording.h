#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "io/recording_writer.h"
#include "sensor/lms100_client.h"

namespace lidarmap::testing {

// Records at 200 scans/s in a child process (RecordingWriter::open(path): the format by the
// name), scan i = the emulator's scan i % n with stamp 1000 + 0.005 i, its telegram and the
// odometry (0.001 i, 0, 0), and kills it with SIGKILL once `at_least` scans are queued. Returns
// the index of the last scan queued, or -1 when the child did not die of the signal.
inline long recordUntilKilled(const std::string& path, const std::vector<sensor::ReceivedScan>& scans,
                              uint32_t at_least = 400) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    close(fds[0]);
    auto w = io::RecordingWriter::open(path);
    if (!w) _exit(3);
    for (uint32_t i = 0;; ++i) {
      io::RecordedScan r;
      r.scan = scans[i % scans.size()].scan;
      r.scan.scan_counter = i;
      r.scan.stamp = 1000.0 + i * 0.005;
      r.raw_telegram = scans[i % scans.size()].raw;
      r.odometry = Pose2D{0.001 * i, 0.0, 0.0};
      w.value()->write(r);
      if (write(fds[1], &i, sizeof i) != sizeof i) _exit(4);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  close(fds[1]);
  uint32_t last = 0;
  while (last < at_least) {
    if (read(fds[0], &last, sizeof last) != static_cast<ssize_t>(sizeof last)) break;
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  close(fds[0]);
  return WIFSIGNALED(status) && last >= at_least ? static_cast<long>(last) : -1;
}

}  // namespace lidarmap::testing
