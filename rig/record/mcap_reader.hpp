// An MCAP reader (https://mcap.dev/spec) for any valid MCAP file: the magic, the Header, then
// the data section's records in file order, up to Data End (the summary after it is not needed
// and not read). Messages come unchunked or in Chunk records, compressed with zstd or lz4 (a
// frame, as MCAP writers write it) or not at all; each chunk's CRC is checked where it has one,
// and a chunk's messages are handed out in log-time order (stable: equal times keep their order).
//
// - A file cut short (its writer was killed) reads back up to its last whole record (a chunk cut
//   in two is lost whole); the reader then reports truncated(). A cut is a record that runs past
//   the end of a file that has no closing magic, or a file that ends without a Data End record.
// - Metadata and Attachment records are kept (metadata(), attachments()); the records it does
//   not need (indexes, private opcodes 0x80..0xFF) are skipped by their length.
// - Every length is checked against the bytes the file still has before anything is allocated,
//   and a chunk's uncompressed size against kMaxChunkBytes, so a corrupt file gives an error
//   naming the file and the byte offset of the bad record (see status()), never a crash or a
//   huge allocation. A record that claims more bytes than remain is a cut in a file without the
//   closing magic if it claims at most kMaxCutRecordBytes, and corruption otherwise.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "rig/record/mcap_writer.hpp"  // Status

namespace hil::record {

/// A Schema record.
struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

/// A Channel record.
struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  ///< 0: no schema
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

/// A Message record.
struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::string data;
  std::uint64_t offset = 0;  ///< byte offset in the file of the record, or of the Chunk that holds it
};

/// A Metadata record.
struct McapMetadata {
  std::string name;
  std::map<std::string, std::string> metadata;
};

/// An Attachment record.
struct McapAttachment {
  std::uint64_t log_time_ns = 0, create_time_ns = 0;
  std::string name, media_type, data;
};

/// A record that runs past the end of a file without the closing magic is taken as the cut of a
/// killed writer if it claims at most this many bytes; a larger claim is corruption.
inline constexpr std::uint64_t kMaxCutRecordBytes = 256ull << 20;
/// The largest uncompressed chunk the reader accepts (larger is taken as corruption).
inline constexpr std::uint64_t kMaxChunkBytes = 256ull << 20;

/// Reads one MCAP file sequentially. Not thread-safe.
class McapReader {
 public:
  McapReader() = default;
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  /// Opens `path` and reads the magic and the Header record. Fails with
  /// "cannot open '<path>': <errno text>", "'<path>' is not an MCAP file: ..." or
  /// "'<path>': corrupt MCAP at byte offset N: ...". A file cut inside its Header opens (and
  /// is truncated() with no messages).
  Status Open(const std::string& path);

  /// The next Message record (Schema and Channel records on the way are collected into
  /// schemas() and channels()). False at the end of the data section, at a cut (truncated())
  /// or at corruption (status() is then the error); every later call returns false too.
  bool Next(McapMessage& out);

  /// Metadata and Attachment records read so far (of the data section), in file order.
  const std::vector<McapMetadata>& metadata() const noexcept { return metadata_; }
  const std::vector<McapAttachment>& attachments() const noexcept { return attachments_; }

  /// Schemas and channels read so far, by ID.
  const std::map<std::uint16_t, McapSchema>& schemas() const noexcept { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& channels() const noexcept { return channels_; }

  /// True once the reader found the file cut short (see the file comment).
  bool truncated() const noexcept { return truncated_; }
  /// True once Next() has returned false.
  bool ended() const noexcept { return ended_; }
  /// Ok, or what made the file unreadable (a corrupt record, a read error).
  const Status& status() const noexcept { return status_; }

  /// Bytes consumed so far, and the file's size (for a fraction done).
  std::uint64_t offset() const noexcept { return offset_; }
  std::uint64_t size() const noexcept { return size_; }
  /// Chunks read so far.
  std::uint64_t chunks() const noexcept { return chunks_; }
  /// The Header's library (e.g. "hil-rig") and profile.
  const std::string& library() const noexcept { return library_; }
  const std::string& profile() const noexcept { return profile_; }
  const std::string& path() const noexcept { return path_; }

  /// Closes the file (Open does it too).
  void Close();

 private:
  enum class Read { kOk, kEnd, kCut, kError };
  Read ReadRecordHeader(std::uint8_t& op, std::uint64_t& length);
  bool ReadBody(std::uint64_t length, std::string& into);
  bool Skip(std::uint64_t length);
  bool Corrupt(std::uint64_t at, const std::string& what);
  bool Cut();
  bool ParseHeader(const std::string& body, std::uint64_t at);
  bool ParseSchema(const std::string& body, std::uint64_t at);
  bool ParseChannel(const std::string& body, std::uint64_t at);
  bool ParseMetadata(const std::string& body, std::uint64_t at);
  bool ParseAttachment(const std::string& body, std::uint64_t at);
  bool OpenChunk(std::uint64_t at);  // body_ holds a Chunk record: decompress, index its messages
  bool NextInChunk(McapMessage& out);

  /// A message of the open chunk: its log time, where its record's content starts and its length.
  struct ChunkMessage {
    std::uint64_t log_time, at, length;
  };

  std::FILE* file_ = nullptr;
  std::string path_;
  std::uint64_t size_ = 0;
  std::uint64_t limit_ = 0;  // records must end by here (size_, or before the closing magic)
  bool closed_ = false;      // the file ends with the closing magic
  std::uint64_t offset_ = 0;
  bool truncated_ = false, ended_ = false;
  Status status_;
  std::string profile_, library_;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::vector<McapMetadata> metadata_;
  std::vector<McapAttachment> attachments_;
  std::string body_;
  std::string chunk_;                         // the open chunk's records, uncompressed
  std::vector<ChunkMessage> chunk_messages_;  // its messages, in log-time order
  std::size_t chunk_next_ = 0;                // the next of chunk_messages_ to hand out
  std::uint64_t chunk_offset_ = 0;            // the open chunk's byte offset in the file
  std::uint64_t chunks_ = 0;
  void* zstd_ = nullptr;  // ZSTD_DCtx, kept across chunks
};

}  // namespace hil::record
