#pragma once

// ROS 1 bags are written by RecordingWriter (format kRos1, or a path not ending in .mcap/.db3);
// these names are kept for the code that writes ROS 1 bags by name.
#include "io/recording_writer.h"

namespace lidarmap::io {

using RosBagWriter = RecordingWriter;
using BagWriterOptions = RecordingWriterOptions;
using BagWriterStats = RecordingWriterStats;

}  // namespace lidarmap::io
