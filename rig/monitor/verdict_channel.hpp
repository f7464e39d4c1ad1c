// The private channel on which hil-rig takes the verdict of the hil-monitor it started: a pipe
// whose write end only that monitor holds (hil-rig passes it as --verdict-fd). hil/verdict on
// DDS stays the live view for everyone else, but any participant of the domain can write it, so
// the verdict of a run is never taken from there (docs/operating.md, "The verdict").
//
// The monitor offers every verdict; the channel carries the latest one at most every
// kVerdictSendInterval of wall time (a state, not a stream: the newest wins) and the last one
// at exit. Each report is one line of JSON of at most PIPE_BUF bytes, so that a write is
// atomic and a reader never sees half of one.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hil.h"

namespace hil::rig {

/// What the monitor reports to hil-rig.
struct VerdictReport {
  hil_Verdict verdict{};
  /// Files the monitor could not write ("recording.mcap: No space left on device"): a run with
  /// any fails.
  std::vector<std::string> output_errors;
  /// hil/verdict samples from another participant than the monitor itself (ignored, alarmed).
  std::uint64_t foreign_verdicts = 0;
};

/// At most one report per this much wall time (the last one always goes at exit).
inline constexpr std::chrono::milliseconds kVerdictSendInterval{100};
/// At most this many output errors per report, each cut to kMaxOutputErrorLength bytes.
inline constexpr std::size_t kMaxOutputErrors = 4;
inline constexpr std::size_t kMaxOutputErrorLength = 240;

/// One report as its line of JSON (with '\n'), at most PIPE_BUF bytes.
std::string EncodeVerdictReport(const VerdictReport& r);
/// The report of one line (without '\n'); nullopt if it is not one (bad JSON, a field missing
/// or of the wrong type, a verdict that fails dds::Validate).
std::optional<VerdictReport> DecodeVerdictReport(const std::string& line);

/// The monitor's end: the write end of the pipe, non-blocking (a monitor never waits on it
/// while the run goes on).
class VerdictChannelWriter {
 public:
  /// Takes `fd` (an inherited pipe's write end); throws std::invalid_argument naming it if it
  /// is not an open pipe.
  explicit VerdictChannelWriter(int fd);
  ~VerdictChannelWriter();
  VerdictChannelWriter(const VerdictChannelWriter&) = delete;
  VerdictChannelWriter& operator=(const VerdictChannelWriter&) = delete;

  /// Keeps `r` as the latest report and sends it if the last send is kVerdictSendInterval old.
  void Offer(const VerdictReport& r, std::chrono::nanoseconds wall_now);
  /// Sends the kept report once its interval has passed (the monitor calls it every loop).
  void Poll(std::chrono::nanoseconds wall_now);
  /// Sends the latest report, waiting up to `timeout` for room in the pipe; true if it went.
  bool Finish(std::chrono::nanoseconds timeout);
  /// Reports sent, and sends that failed (a full pipe is retried, not counted).
  std::uint64_t sent() const { return sent_; }
  std::uint64_t errors() const { return errors_; }

 private:
  bool TrySend();
  int fd_;
  std::optional<VerdictReport> pending_;
  std::chrono::nanoseconds last_sent_{std::chrono::nanoseconds::min() / 2};
  std::uint64_t sent_ = 0, errors_ = 0;
};

/// hil-rig's end: makes the pipe, hands its write end to the monitor, reads the reports.
class VerdictChannelReader {
 public:
  /// Creates the pipe (both ends close-on-exec; ChildProcess passes the write end on).
  VerdictChannelReader();
  ~VerdictChannelReader();
  VerdictChannelReader(const VerdictChannelReader&) = delete;
  VerdictChannelReader& operator=(const VerdictChannelReader&) = delete;

  /// The write end, for the monitor (-1 once closed here).
  int write_fd() const { return write_fd_; }
  /// Closes this process's copy of the write end (after the monitor has started): the reader
  /// then sees the end of the channel when the monitor exits.
  void CloseWriteEnd();
  /// Reads what has arrived without blocking; true if a new report came.
  bool Poll();
  /// The newest report, if any.
  const std::optional<VerdictReport>& latest() const { return latest_; }
  /// Lines that were not reports (counted, never taken).
  std::uint64_t malformed() const { return malformed_; }

 private:
  int read_fd_ = -1, write_fd_ = -1;
  std::string buffer_;
  std::optional<VerdictReport> latest_;
  std::uint64_t malformed_ = 0;
};

}  // namespace hil::rig
