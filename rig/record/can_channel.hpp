// The CAN bus in a recording: candump logs (hil-simulator's can.log) added to an MCAP file as
// one channel per bus ("can/<bus>"), each message a hil::CanFrames (idl/can_frames.idl, schema
// encoding omgidl, message encoding cdr): the frames of one SYNC period, each with its id,
// flags, data and receive time. The recording's messages stay as they were (same channels,
// bytes and times), its metadata and attachments too; the CAN batches go in among them by log
// time.
//
// CanBatcher is the pure part (frames in, batches out; no I/O, no clock); AddCanChannels does
// the files.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "interfaces/can/codec.hpp"
#include "rig/record/mcap_writer.hpp"  // Status

namespace hil::record {

/// The longest batch: a period with more frames is cut into several.
inline constexpr std::size_t kMaxFramesPerBatch = 256;

/// One batch: the frames of one period of one bus (a CanFrames message before serialization).
struct CanBatch {
  std::int64_t period_start_ns = 0;   ///< log time of the period's start
  std::vector<can::CanFrame> frames;  ///< stamp_ns: log time
};

/// Groups frames, in the order received (times not going back), into one batch per period
/// [k * period, (k + 1) * period) of log time, at most kMaxFramesPerBatch frames each.
class CanBatcher {
 public:
  /// Throws std::invalid_argument for a period that is not positive.
  explicit CanBatcher(std::int64_t period_ns);
  /// Adds a frame (its stamp_ns already in log time); returns the batch it completed, if any.
  std::optional<CanBatch> Add(const can::CanFrame& frame);
  /// The last batch (at the end of the log), if it has frames.
  std::optional<CanBatch> Finish();

 private:
  std::int64_t period_ns_;
  CanBatch open_;
};

/// One candump log to add: its path, the bus's name (the channel is "can/<bus>"), and what to
/// subtract from its stamps to get the recording's log time (the wall-clock time of rig time 0).
struct CanLogSource {
  std::string path;
  std::string bus;
  std::int64_t offset_ns = 0;
};

/// What AddCanChannels did.
struct CanChannelsResult {
  std::uint64_t messages = 0;  ///< the recording's messages, copied
  std::uint64_t frames = 0;    ///< CAN frames added
  std::uint64_t batches = 0;   ///< CanFrames messages added
};

/// Rewrites the MCAP file `mcap_path` with a channel per log of `logs` added, frames batched by
/// `period_ns`. The new file is written beside it and renamed over it only once complete: on any
/// failure (a log that does not parse, a full disk) the recording is left as it was and the
/// status names the file, line or reason. `options` are the writer's.
Status AddCanChannels(const std::string& mcap_path, const std::vector<CanLogSource>& logs, std::int64_t period_ns,
                      CanChannelsResult* result = nullptr, McapWriterOptions options = {});

}  // namespace hil::record
