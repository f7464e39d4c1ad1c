// An alarm a simulator component raises: the node publishes it on hil/alarm with its own name
// as the source (docs/icd.md, "Alarms"). Components return these instead of publishing.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "hil.h"

namespace hil::sim {

/// One alarm: what hil/alarm carries apart from the source.
struct AlarmEvent {
  hil_Severity severity = hil_SEVERITY_INFO;
  std::uint32_t code = 0;                   ///< docs/icd.md, "Alarms"
  std::chrono::nanoseconds sample_time{0};  ///< the plant's time it refers to
  std::string text;                         ///< at most hil_Alarm.text's size is published
};

}  // namespace hil::sim
