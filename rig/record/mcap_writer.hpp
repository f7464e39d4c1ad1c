// An MCAP writer (https://mcap.dev/spec) for recording a run: JSON messages on a few channels.
//
// Records go unchunked and uncompressed straight into the data section, so a reader of a file
// cut short (the process was killed) still gets every record written out whole before the cut.
// Close() appends Data End, a summary (Schema, Channel and Statistics records, grouped), one
// Summary Offset record per group, the Footer and the closing magic.
//
// Crash safety without a clock: the writer fflush()es whenever the log time of a message is at
// least `flush_period_ns` past the log time of the previous flush, so after a SIGKILL the file
// holds every message older than about one flush period before the last one written.
//
// A full disk: the writer keeps space allocated ahead of what it has written (fallocate beyond
// the file's size, about 1 MiB), so a full disk shows when that space cannot be extended, and
// from then on every call fails with that error while the file still has room to be closed
// valid: Close() writes the summary and footer into the space kept, gives the rest back, and
// returns the error (the recording ends at the last message written). Where a write fails all
// the same (a file system that cannot allocate ahead, a file size limit), the file is cut back
// to the last flush before it is closed: the messages buffered since are lost.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hil::record {

/// Outcome of a writer call: success, or a message saying what failed (and where).
class [[nodiscard]] Status {
 public:
  /// Success.
  Status() = default;
  /// A failure described by `message`.
  static Status Error(std::string message) { return Status(std::move(message)); }

  /// True on success.
  bool ok() const noexcept { return !failed_; }
  explicit operator bool() const noexcept { return ok(); }
  /// Empty on success, else what failed.
  const std::string& message() const noexcept { return message_; }

 private:
  explicit Status(std::string message) : message_(std::move(message)), failed_(true) {}
  std::string message_;
  bool failed_ = false;
};

/// Default flush period of both writers: 1 s of log time.
inline constexpr std::int64_t kDefaultFlushPeriodNs = 1'000'000'000;

/// Options of McapWriter.
struct McapWriterOptions {
  /// fflush() at least this often, in log time (the times passed to Write; no clock is read).
  /// <= 0 flushes after every message.
  std::int64_t flush_period_ns = kDefaultFlushPeriodNs;
  /// If true, every flush (periodic or Flush()) also fdatasync()s the file.
  bool sync_on_flush = false;
};

/// Writes one MCAP file: magic, Header (profile "", library "hil-rig"), then Schema, Channel and
/// Message records in the order of the calls, unchunked; the summary and footer on Close().
///
/// Schema and channel IDs are assigned 1, 2, 3, ... in the order of AddSchema / AddChannel.
/// Timestamps are int64 ns as given (negative ones are written as 0). Log times never go
/// backwards within a file: a Write whose log time is older than the previous message's is
/// recorded with the previous log time instead (publish time is kept as given).
/// Write does not allocate (beyond what stdio does on its own): the record header is built in a
/// member buffer and stdio buffers 64 KiB. Not thread-safe.
class McapWriter {
 public:
  /// A writer with no file open.
  explicit McapWriter(McapWriterOptions options = {});
  /// Closes the file (writing the summary and footer) if it is still open.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Creates (truncates) `path` and writes the magic and the Header record. Closes a file
  /// already open first. Fails with "McapWriter: cannot open '<path>' for writing: <errno text>".
  Status Open(const std::string& path);

  /// Writes a Schema record; returns its ID (>= 1), or 0 if no file is open, a field is longer
  /// than 4 GiB or the write failed. `encoding` is e.g. "jsonschema"; `data` the schema itself.
  std::uint16_t AddSchema(std::string_view name, std::string_view encoding, std::string_view data);

  /// Writes a Channel record; returns its ID (>= 1), or 0 if no file is open, `schema_id` is
  /// neither 0 (no schema) nor an ID returned by AddSchema, or the write failed.
  /// `message_encoding` is e.g. "json"; `metadata` goes into the record's map.
  std::uint16_t AddChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                           const std::map<std::string, std::string>& metadata = {});

  /// Writes a Message record on `channel_id`. Fails, writing nothing, if no file is open or the
  /// channel was not added; fails if stdio reports a write error. May fflush (see the class).
  Status Write(std::uint16_t channel_id, std::uint32_t sequence, std::int64_t log_time_ns, std::int64_t publish_time_ns,
               std::span<const std::byte> data);
  /// As above, with the message bytes as a string (e.g. JSON text).
  Status Write(std::uint16_t channel_id, std::uint32_t sequence, std::int64_t log_time_ns, std::int64_t publish_time_ns,
               std::string_view data);

  /// fflush()es the file (and fdatasync()s it if options.sync_on_flush). Ok if no file is open.
  Status Flush();

  /// Writes Data End, the summary, the footer and the magic, and closes the file. Ok if no file
  /// is open; after a failure (a full disk) the file is still closed valid, up to the last
  /// message written, and the first failure is returned. The counters below keep their values
  /// until the next Open().
  Status Close();

  /// True between a successful Open() and Close().
  bool IsOpen() const noexcept { return file_ != nullptr; }
  /// Messages written on `channel_id` (0 for an unknown channel).
  std::uint64_t MessageCount(std::uint16_t channel_id) const noexcept;
  /// Messages written on all channels.
  std::uint64_t TotalMessages() const noexcept { return total_messages_; }

 private:
  struct SchemaInfo {
    std::string name, encoding, data;
  };
  struct ChannelInfo {
    std::uint16_t schema_id = 0;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
    std::uint64_t messages = 0;
  };

  Status WriteBytes(const void* data, std::size_t size);
  Status Reserve(std::uint64_t upcoming);  // keeps kReserveLowBytes allocated beyond the next `upcoming` bytes
  Status Broken(Status st);                // the first failure: every later call returns it
  Status WriteScratch();                   // writes scratch_ and clears it
  Status Fail(const char* what, int err) const;

  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> stdio_buffer_;  ///< file_'s buffer (outlives it; kept across Open)
  std::string path_;
  std::uint64_t offset_ = 0;           // bytes written so far = file offset of the next record
  std::uint64_t durable_offset_ = 0;   // offset_ at the last successful flush (a record boundary)
  std::uint64_t reserved_end_ = 0;     // the file is allocated up to here (beyond its size)
  bool reserving_ = true;              // false where the file system cannot allocate ahead
  bool failed_ = false;                // a write, flush or reservation failed: the recording has ended
  bool write_failed_ = false;          // a write or flush failed (not the reservation): cut back at Close
  bool closing_ = false;               // in Close(): writes go into the space kept
  std::string failure_;                // the first failure's message
  std::vector<SchemaInfo> schemas_;    // schemas_[id - 1]
  std::vector<ChannelInfo> channels_;  // channels_[id - 1]
  std::uint64_t total_messages_ = 0;
  std::uint64_t first_log_time_ = 0;
  std::uint64_t last_log_time_ = 0;
  std::uint64_t last_flush_log_time_ = 0;
  std::vector<unsigned char> scratch_;     // Schema / Channel records and the summary
  unsigned char message_header_[31] = {};  // opcode, length, channel, sequence, two times
};

}  // namespace hil::record
