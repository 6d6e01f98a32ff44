// The library's release version, in the lowest layer so that every consumer
// (the cores, the board images, the simulator and its tools) sees the same
// number. Changed with each release entry of CHANGELOG.md.
#pragma once

#define UNTANGLE_VERSION_MAJOR 0
#define UNTANGLE_VERSION_MINOR 2
#define UNTANGLE_VERSION_PATCH 0
#define UNTANGLE_VERSION_STRING "0.2.0"

namespace untangle {

constexpr int kVersionMajor = UNTANGLE_VERSION_MAJOR;
constexpr int kVersionMinor = UNTANGLE_VERSION_MINOR;
constexpr int kVersionPatch = UNTANGLE_VERSION_PATCH;
constexpr const char* kVersionString = UNTANGLE_VERSION_STRING;

}  // namespace untangle
