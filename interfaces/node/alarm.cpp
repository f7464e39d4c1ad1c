#include "interfaces/node/alarm.hpp"

#include <spdlog/spdlog.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace hil::node {

AlarmPublisher::AlarmPublisher(const dds::Participant& p, const std::string& source, const time::Clock& clock)
    : topic_(p), writer_(p, topic_), clock_(clock), source_(source) {}

bool AlarmPublisher::Raise(hil_Severity severity, std::uint32_t code, time::Nanoseconds sample_time, const char* fmt,
                           ...) {
  hil_Alarm al{};
  al.sample_time_ns = sample_time.count();
  al.severity = severity;
  std::strncpy(al.source, source_.c_str(), sizeof(al.source) - 1);
  al.code = code;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(al.text, sizeof(al.text), fmt, args);
  va_end(args);
  ++raised_;
  if (severity >= hil_SEVERITY_ERROR) spdlog::warn("alarm {}: {}", code, al.text);
  else spdlog::info("alarm {}: {}", code, al.text);
  if (writer_.Publish(al, clock_.Now())) return true;
  ++dropped_;
  return false;
}

}  // namespace hil::node
