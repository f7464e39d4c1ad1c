// An alarm a component of hil-monitor raises; the node publishes it on hil/alarm under its own
// name, at the rig's time (docs/icd.md, "Alarms").
#pragma once

#include <cstdint>
#include <string>

#include "hil.h"

namespace hil::rig {

/// One alarm event: its code (docs/icd.md, "Alarms"), severity and text.
struct MonitorAlarm {
  hil_Severity severity;
  std::uint32_t code;
  std::string text;
};

}  // namespace hil::rig
