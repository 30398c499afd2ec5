#pragma once

#include <string>
#include <string_view>

#include "common/result.h"
#include "io/recording.h"

namespace lidarmap::io {

// Reads a CARMEN log (.clf, .log): the text format of the CARMEN robot navigation toolkit's
// logger, one message per line ("TYPE field field ... ipc_timestamp ipc_hostname
// logger_timestamp"), '#' starting a comment line. The Freiburg and MIT SLAM benchmark logs
// use it.
//
// Scans come from one laser message type, the first present in this order:
//   ROBOTLASER1  start angle, resolution and maximum range as written; readings >= maximum_range
//                are no return (0); intensities from the remissions when there is one per beam;
//                odometry = robot_pose (laser_pose, the laser's pose, is not kept).
//   FLASER       front laser without geometry fields. CARMEN convention: 180 degrees centred
//                ahead, angle_min = -90 deg, increment = 180 deg / (num_readings - 1); readings
//                >= 80 m are no return (SICK LMS2xx logs write 81.91 m, the 13-bit cm maximum),
//                range_max = 80 m; odometry = odom_x odom_y odom_theta (raw odometry; x y theta
//                is the laser pose, possibly corrected).
//   RAWLASER1..4 geometry as ROBOTLASER1, no pose.
// Every scan gets range_min = 0.01 m (the logs carry none; 0 stays "no return"), stamp =
// ipc_timestamp (parsed exactly: printing it with %.6f gives back the logged text),
// scan_counter = its index in Recording::scans. ODOM lines fill Recording::odometry.
//
// Nothing is dropped silently. A malformed laser or ODOM line is skipped with an issue naming
// its line ("line 7: FLASER declares 361 readings, 200 present", "line 9: bad number 'abc' in
// FLASER field 12"); a message type that is not read (PARAM, TRUEPOS, another laser) is one issue
// per type with its line count. Fails only when the file cannot be read, is empty or binary, or
// holds no usable laser line; the message says which.
Result<Recording> readCarmenLog(const std::string& path);

// The same for a log already in memory; `path` is only used in messages and Recording::path.
Result<Recording> parseCarmenLog(std::string_view text, const std::string& path);

}  // namespace lidarmap::io
