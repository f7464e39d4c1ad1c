// An MCAP writer (https://mcap.dev/spec) for recording a run: messages on a few channels, in
// chunks compressed with zstd, indexed, with a summary that lets an indexed reader (Foxglove,
// @mcap/core's McapIndexedReader) seek without reading the whole file.
//
// Layout: magic, Header, then Schema, Channel, Metadata and Attachment records as they are added
// (outside chunks, so that a streaming reader has every schema and channel before the chunk that
// uses them), and the messages in Chunk records, each followed by one Message Index record per
// channel it holds. Close() appends Data End, the summary (Schema, Channel, Statistics, Chunk
// Index, Attachment Index and Metadata Index records, grouped), one Summary Offset record per
// group, the Footer and the closing magic. With `chunk_bytes` = 0 the messages go unchunked
// straight into the data section instead (no compression, no indexes).
//
// Crash safety without a clock: a chunk is closed, written and fflush()ed when it holds
// `chunk_bytes` of records or when a message's log time is at least `flush_period_ns` past the
// chunk's first, so after a SIGKILL the file holds every chunk but the open one: every message
// older than about one flush period before the last one written.
//
// A full disk: the writer keeps space allocated ahead of what it has written (fallocate beyond
// the file's size) for the open chunk and the summary, so a full disk shows when that space
// cannot be extended, and from then on every call fails with that error while the file still has
// room to be closed valid: Close() writes the open chunk, the summary and the footer into the
// space kept, gives the rest back, and returns the error (the recording ends at the last message
// written). Where a write fails all the same (a file system that cannot allocate ahead, a file
// size limit), the file is cut back to the last flush before it is closed: the messages since
// are lost.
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
/// Default chunk size: 1 MiB of uncompressed records.
inline constexpr std::size_t kDefaultChunkBytes = 1u << 20;
/// Default zstd level: zstd's own default, about 3 % of a core for a default run's recording.
inline constexpr int kDefaultZstdLevel = 3;

/// How McapWriter compresses its chunks.
enum class McapCompression : std::uint8_t {
  kNone,  ///< chunks stored as they are (compression "")
  kZstd,  ///< Zstandard (compression "zstd")
};

/// Options of McapWriter.
struct McapWriterOptions {
  /// Close the open chunk and fflush() at least this often, in log time (the times passed to
  /// Write; no clock is read). <= 0 flushes after every message (a chunk per message).
  std::int64_t flush_period_ns = kDefaultFlushPeriodNs;
  /// If true, every flush (periodic or Flush()) also fdatasync()s the file.
  bool sync_on_flush = false;
  /// A chunk closes once it holds this many bytes of records; 0 writes no chunks (every record
  /// unchunked in the data section, uncompressed and unindexed).
  std::size_t chunk_bytes = kDefaultChunkBytes;
  /// The chunks' compression.
  McapCompression compression = McapCompression::kZstd;
  /// zstd's compression level (1..19) where compression is kZstd.
  int zstd_level = kDefaultZstdLevel;
  /// The Header's profile (e.g. "ros2"; "" for none).
  std::string profile;
};

/// Writes one MCAP file: magic, Header (options' profile, library "hil-rig"), then Schema,
/// Channel, Metadata and Attachment records in the order of the calls, the messages in chunks
/// (see the file comment); the summary and footer on Close().
///
/// Schema and channel IDs are assigned 1, 2, 3, ... in the order of AddSchema / AddChannel.
/// Timestamps are int64 ns as given (negative ones are written as 0). Log times never go
/// backwards within a file: a Write whose log time is older than the previous message's is
/// recorded with the previous log time instead (publish time is kept as given).
/// Write does not allocate in steady state: the chunk, its message indexes and the compressed
/// chunk reuse their buffers; only the summary's chunk index grows, by one entry per chunk, into
/// space reserved in batches. Not thread-safe.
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

  /// Writes a Metadata record: a name and its key/value pairs (e.g. "run": scenario, seed, mode).
  /// Fails if no file is open, a field is longer than 4 GiB, or the write failed.
  Status AddMetadata(std::string_view name, const std::map<std::string, std::string>& metadata);

  /// Writes an Attachment record: a file's bytes with its name and media type (e.g.
  /// "scenario.yaml", "application/yaml") and the log and creation times. Fails like AddMetadata.
  Status AddAttachment(std::string_view name, std::string_view media_type, std::string_view data,
                       std::int64_t log_time_ns, std::int64_t create_time_ns);

  /// Adds a Message record on `channel_id` to the open chunk (or writes it, unchunked). Fails,
  /// writing nothing, if no file is open or the channel was not added; fails if stdio reports a
  /// write error. May close the chunk and fflush (see the class).
  Status Write(std::uint16_t channel_id, std::uint32_t sequence, std::int64_t log_time_ns, std::int64_t publish_time_ns,
               std::span<const std::byte> data);
  /// As above, with the message bytes as a string (e.g. JSON text).
  Status Write(std::uint16_t channel_id, std::uint32_t sequence, std::int64_t log_time_ns, std::int64_t publish_time_ns,
               std::string_view data);

  /// Writes the open chunk (if it holds messages) and fflush()es the file (and fdatasync()s it if
  /// options.sync_on_flush). Ok if no file is open.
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
  /// Chunks written so far.
  std::uint64_t ChunkCount() const noexcept { return chunks_.size(); }
  /// Bytes written to the file so far.
  std::uint64_t BytesWritten() const noexcept { return offset_; }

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
  /// One message's entry in its channel's Message Index: log time, offset in the chunk's records.
  struct IndexEntry {
    std::uint64_t log_time, offset;
  };
  /// A chunk written, for its Chunk Index record; its message indexes' offsets are
  /// index_offsets_[first_index_offset, first_index_offset + index_offset_count).
  struct ChunkInfo {
    std::uint64_t start_time, end_time, offset, length, index_length, compressed_size, uncompressed_size;
    std::size_t first_index_offset, index_offset_count;
  };
  /// A Message Index record of a chunk: the channel and the record's file offset.
  struct IndexOffset {
    std::uint16_t channel;
    std::uint64_t offset;
  };
  /// A Metadata or Attachment record written, for its index record in the summary.
  struct RecordInfo {
    std::uint64_t offset, length, log_time = 0, create_time = 0, data_size = 0;
    std::string name, media_type;
  };
  /// The counters as they were at the last flush, for a file cut back to it.
  struct Counts {
    std::uint64_t total = 0, first_log_time = 0, last_log_time = 0;
    std::size_t chunks = 0, metadata = 0, attachments = 0, index_offsets = 0;
  };

  bool chunked() const noexcept { return options_.chunk_bytes > 0; }
  Status WriteBytes(const void* data, std::size_t size);
  Status Reserve(std::uint64_t upcoming);  // keeps room for the summary beyond the next `upcoming` bytes
  Status Broken(Status st);                // the first failure: every later call returns it
  Status WriteScratch();                   // writes scratch_ and clears it
  Status WriteChunk();                     // the open chunk and its message indexes
  Status Fail(const char* what, int err) const;
  std::uint64_t OpenChunkBound() const noexcept;  // the most the open chunk takes in the file

  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> stdio_buffer_;  ///< file_'s buffer (outlives it; kept across Open)
  std::string path_;
  std::uint64_t offset_ = 0;           // bytes written so far = file offset of the next record
  std::uint64_t durable_offset_ = 0;   // offset_ at the last successful flush (a record boundary)
  std::uint64_t reserved_end_ = 0;     // the file is allocated up to here (beyond its size)
  std::uint64_t summary_bytes_ = 0;    // what the summary will take, as records are added
  bool reserving_ = true;              // false where the file system cannot allocate ahead
  bool failed_ = false;                // a write, flush or reservation failed: the recording has ended
  bool write_failed_ = false;          // a write or flush failed (not the reservation): cut back at Close
  bool closing_ = false;               // in Close(): writes go into the space kept
  std::string failure_;                // the first failure's message
  std::vector<SchemaInfo> schemas_;    // schemas_[id - 1]
  std::vector<ChannelInfo> channels_;  // channels_[id - 1]
  std::vector<std::uint64_t> durable_channel_messages_;  // channels_[i].messages at the last flush
  Counts durable_;
  std::uint64_t total_messages_ = 0;
  std::uint64_t first_log_time_ = 0;
  std::uint64_t last_log_time_ = 0;
  std::uint64_t last_flush_log_time_ = 0;
  std::vector<unsigned char> scratch_;     // Schema / Channel / Metadata records and the summary
  unsigned char message_header_[31] = {};  // opcode, length, channel, sequence, two times
  // The open chunk: its records, their time span, each channel's message index.
  std::vector<unsigned char> chunk_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  std::size_t chunk_messages_ = 0;
  std::vector<std::vector<IndexEntry>> chunk_index_;  // chunk_index_[channel id - 1]
  std::vector<unsigned char> compressed_;             // the chunk compressed, reused
  std::vector<unsigned char> index_records_;          // the chunk's Message Index records, reused
  void* zstd_ = nullptr;                              // ZSTD_CCtx, kept across chunks and files
  std::vector<ChunkInfo> chunks_;
  std::vector<IndexOffset> index_offsets_;
  std::vector<RecordInfo> metadata_, attachments_;
};

}  // namespace hil::record
