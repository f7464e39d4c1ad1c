// The one way a node raises an alarm: an Alarm sample on hil/alarm with the node's name as its
// source, a code of the contract (hil_ALARM_* of idl/hil.idl, listed in docs/icd.md "Alarms"),
// a printf-style text cut to the IDL's 128 bytes, and a log line (errors and critical alarms
// as warnings, the others as information). Every alarm raised is counted.
#pragma once

#include <cstdint>
#include <string>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/writer_thread.hpp"
#include "interfaces/time/clock.hpp"

namespace hil::node {

/// Publishes one node's alarms.
class AlarmPublisher {
 public:
  /// Alarms of node `source` (cut to the IDL's 64 bytes); publish times from `clock`.
  AlarmPublisher(const dds::Participant& p, const std::string& source, const time::Clock& clock);

  /// From now on Raise() queues for `thread` (real time: the write runs off the loop). Before
  /// the thread's Start().
  void OffloadTo(dds::WriterThread& thread) { writer_.OffloadTo(thread); }

  /// Raises alarm `code` (hil_ALARM_*) of `severity` at the node's `sample_time`; the text is
  /// printf's `fmt` with the arguments. Returns false if it could not be queued (the ring was
  /// full; counted in dropped()).
  bool Raise(hil_Severity severity, std::uint32_t code, time::Nanoseconds sample_time, const char* fmt, ...)
      __attribute__((format(printf, 5, 6)));

  /// Alarms raised so far.
  std::uint64_t raised() const { return raised_; }
  /// Alarms that could not be queued.
  std::uint64_t dropped() const { return dropped_; }

 private:
  dds::Topic<hil_Alarm> topic_;
  dds::QueuedWriter<hil_Alarm> writer_;
  const time::Clock& clock_;
  std::string source_;
  std::uint64_t raised_ = 0, dropped_ = 0;
};

}  // namespace hil::node
