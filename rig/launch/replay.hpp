// `hil-rig replay`: plays a recording (the MCAP file hil-monitor --record writes, e.g. a run's
// recording.mcap) back onto DDS at its recorded pace, and optionally a candump log (the run's
// can.log) onto a CAN transport on the same time base.
//
// - One writer per recorded rig topic, with the QoS the rig's own publishers use
//   (dds::Writer's default for the topic's kind). Each message is published at
//   (log_time - first_log_time) / speed after the start (less the jumps below), on absolute
//   deadlines of the monotonic clock (interfaces/time). A sample keeps every recorded field (seq included)
//   except publish_time_ns, stamped with the clock when it is written.
// - The CAN log's frames are merged with the messages by time: its stamps must be on the
//   recording's time base (hil-simulator --can-log stamps CLOCK_MONOTONIC in real time and
//   simulated time in lockstep, as the recording's log times are); a log whose times do not
//   overlap the recording's (e.g. a candump of a real bus, stamped with the wall clock) is bad
//   input.
// - A stretch of more than 5 s with neither a message nor a frame is a jump of the time base,
//   not a pause (the rig publishes its health every second), and is played as no time: in real
//   time hil-monitor's first health sample is stamped 0 and everything after it CLOCK_MONOTONIC.
// - The whole recording (and log) is read and checked once before anything is sent: a missing,
//   corrupt or undecodable file is bad input (exit 2, one line naming the file and the byte
//   offset or line). A file cut short is replayed up to its last whole record, with a warning.
// - Before the first message it waits (up to `wait_readers_s`) for every writer to match a
//   reader: discovery is asynchronous, and a volatile or best-effort reader never gets what was
//   written before it matched. At the end it waits (up to 2 s) for reliable readers to
//   acknowledge everything.
#pragma once

#include <string>
#include <vector>

namespace hil::rig {

struct ReplayArgs {
  std::string file;    ///< the MCAP recording
  double speed = 1.0;  ///< 0.1..1000, x the recorded pace
  int domain = 0;      ///< DDS domain to publish on
  std::string dds_profile = "loopback";
  std::string dds_security;         ///< a PKI directory: publish as its `replay` identity (DDS Security)
  std::string can_log;              ///< candump -l log to send ("": the recording's can/ channel); needs can_uri
  std::string can_uri;              ///< CAN transport for the frames ("": no CAN)
  std::vector<std::string> topics;  ///< replay only these topics (empty: every rig topic)
  double wait_readers_s = 2.0;      ///< wait this long at most for readers before starting
  bool progress = true;             ///< progress line on a terminal
};

/// Runs the replay; prints a summary (messages per topic). Returns 0 when everything was sent
/// (also for a file cut short), 2 on bad input, 1 on a DDS failure or when CAN frames were
/// dropped or failed, 128 + the signal after SIGINT, SIGTERM or SIGHUP.
int RunReplayCommand(const ReplayArgs& a);

}  // namespace hil::rig
