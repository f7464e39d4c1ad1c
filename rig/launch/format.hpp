// Small text helpers shared by hil-rig's commands (run, replay).
#pragma once

#include <cstdio>
#include <string>

namespace hil::rig {

/// `v` with up to six significant digits (printf "%.6g"), for messages that quote a value.
inline std::string FormatG(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace hil::rig
