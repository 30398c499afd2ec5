#pragma once

namespace lidarmap::app {

// Shown in the About box and by --version.
inline constexpr const char* kAppName = "LidarMap Workstation";
inline constexpr const char* kAppVersion = "0.1.0";  // keep equal to project(VERSION) in CMake
inline constexpr const char* kOrganisation = "LidarMap";

}  // namespace lidarmap::app
