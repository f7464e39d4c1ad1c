#include "rig/record/mcap_writer.hpp"

#include "rig/record/mcap_format.hpp"

#include <fcntl.h>
#include <stdio_ext.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace hil::record {
namespace {

using namespace mcap;  // kMagic and the opcodes (rig/record/mcap_format.hpp)

constexpr char kLibrary[] = "hil-rig";

// The stdio buffer, given to setvbuf (glibc ignores a size without a buffer and uses 4 KiB: a
// default lockstep run wrote 4 KiB at a time, over a thousand write calls a second). A second
// of a default run's recording is about 250 KiB, so a flush per second is about one write.
constexpr std::size_t kStdioBufferBytes = 256 * 1024;
// The space kept allocated ahead of the write position (fallocate, beyond the file's size), so
// that when the disk fills the recording still has room to close as a valid file: it is
// extended by kReserveStepBytes whenever less than kReserveLowBytes is left, and a full disk
// shows at that extension, while everything buffered (kStdioBufferBytes) and the summary
// (schemas, channels, statistics: tens of KiB) still fit in what is left.
constexpr std::uint64_t kReserveStepBytes = 1024 * 1024;
constexpr std::uint64_t kReserveLowBytes = 384 * 1024;
constexpr std::uint64_t kMaxU32 = 0xFFFFFFFFu;
constexpr std::size_t kMaxIds = 0xFFFF;  // IDs are uint16 and 0 is not handed out

// CRC-32 (IEEE 802.3, as MCAP's CRCs): zlib's.
std::uint32_t Crc32(const unsigned char* p, std::size_t n, std::uint32_t crc = 0) {
  while (n > 0) {
    const auto step = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, p, step));
    p += step;
    n -= step;
  }
  return crc;
}

// Room the summary takes per record kept for it beyond its strings (Chunk Index: 9 + 4 * 8 + 4
// + 8 + 4 + "zstd" + 2 * 8; per message index offset 10).
constexpr std::uint64_t kChunkIndexBytes = 96;
constexpr std::uint64_t kIndexOffsetBytes = 10;
constexpr std::uint64_t kRecordIndexBytes = 64;
// Chunk index entries reserved at a time, so that a chunk's Write does not allocate.
constexpr std::size_t kChunksReservedAtOnce = 4096;
// Message index entries reserved per channel when it is added.
constexpr std::size_t kIndexEntriesReserved = 4096;
// Per chunk record: opcode, length, start, end, uncompressed size, CRC, compression, records' length.
constexpr std::size_t kChunkHeaderBytes = 1 + 8 + 8 + 8 + 8 + 4 + 4 + 4 + 8;

void PutLe(unsigned char* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}

std::uint64_t ToTimestamp(std::int64_t ns) { return ns < 0 ? 0 : static_cast<std::uint64_t>(ns); }

// Little-endian serialisation into a growing byte buffer.
class Buf {
 public:
  explicit Buf(std::vector<unsigned char>& b) : b_(b) {}
  std::size_t size() const { return b_.size(); }
  void U8(std::uint8_t v) { b_.push_back(v); }
  void U16(std::uint16_t v) { Le(v, 2); }
  void U32(std::uint32_t v) { Le(v, 4); }
  void U64(std::uint64_t v) { Le(v, 8); }
  void Raw(std::string_view s) { b_.insert(b_.end(), s.begin(), s.end()); }
  void Str(std::string_view s) {  // uint32 byte length + bytes (String and length-prefixed Bytes)
    U32(static_cast<std::uint32_t>(s.size()));
    Raw(s);
  }
  // A record: opcode, uint64 content length (patched by End), content.
  std::size_t Begin(std::uint8_t op) {
    const std::size_t start = b_.size();
    U8(op);
    U64(0);
    return start;
  }
  void End(std::size_t start) { PutLe(&b_[start + 1], b_.size() - start - 9, 8); }
  // A Map or Array: uint32 byte length (patched by EndLength), entries.
  std::size_t BeginLength() {
    const std::size_t start = b_.size();
    U32(0);
    return start;
  }
  void EndLength(std::size_t start) { PutLe(&b_[start], b_.size() - start - 4, 4); }

 private:
  void Le(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) b_.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  std::vector<unsigned char>& b_;
};

void AppendSchema(Buf& b, std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data) {
  const std::size_t r = b.Begin(kOpSchema);
  b.U16(id);
  b.Str(name);
  b.Str(encoding);
  b.Str(data);
  b.End(r);
}

void AppendMap(Buf& b, const std::map<std::string, std::string>& m) {
  const std::size_t at = b.BeginLength();
  for (const auto& [key, value] : m) {
    b.Str(key);
    b.Str(value);
  }
  b.EndLength(at);
}

void AppendChannel(Buf& b, std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                   std::string_view message_encoding, const std::map<std::string, std::string>& metadata) {
  const std::size_t r = b.Begin(kOpChannel);
  b.U16(id);
  b.U16(schema_id);
  b.Str(topic);
  b.Str(message_encoding);
  AppendMap(b, metadata);
  b.End(r);
}

const char* CompressionName(McapCompression c) { return c == McapCompression::kZstd ? "zstd" : ""; }

}  // namespace

McapWriter::McapWriter(McapWriterOptions options) : options_(options) {}

McapWriter::~McapWriter() {
  (void)Close();
  ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
}

Status McapWriter::Fail(const char* what, int err) const {
  return Status::Error(std::string("McapWriter: cannot ") + what + " '" + path_ + "': " + std::strerror(err));
}

Status McapWriter::WriteBytes(const void* data, std::size_t size) {
  if (failed_) return Status::Error(failure_);
  if (size != 0 && std::fwrite(data, 1, size, file_) != size) {
    write_failed_ = true;
    return Broken(Fail("write", errno));
  }
  offset_ += size;
  return {};
}

Status McapWriter::Reserve(std::uint64_t upcoming) {
  if (failed_) return Status::Error(failure_);
  const std::uint64_t end = offset_ + upcoming;
  const std::uint64_t low = kReserveLowBytes + summary_bytes_;
  if (!reserving_ || closing_ || (reserved_end_ > end && reserved_end_ - end >= low)) return {};
  const int fd = ::fileno(file_);
  const auto start = static_cast<off_t>(std::max(reserved_end_, offset_));
  const std::uint64_t step = std::max(kReserveStepBytes, end + low - static_cast<std::uint64_t>(start));
  if (::fallocate(fd, FALLOC_FL_KEEP_SIZE, start, static_cast<off_t>(step)) == 0) {
    reserved_end_ = static_cast<std::uint64_t>(start) + step;
    return {};
  }
  const int err = errno;
  if (err == EOPNOTSUPP || err == ENOSYS) {  // a file system without it: writes fail where they fail
    reserving_ = false;
    return {};
  }
  // The disk is full (or the file at its size limit): what is written stays, within the space
  // kept, and Close() ends the file there.
  return Broken(Fail("reserve space for", err));
}

Status McapWriter::Broken(Status st) {
  if (!failed_) {
    failed_ = true;
    failure_ = st.message();
  }
  return st;
}

Status McapWriter::WriteScratch() {
  Status st = Reserve(scratch_.size());
  if (st) st = WriteBytes(scratch_.data(), scratch_.size());
  scratch_.clear();
  return st;
}

Status McapWriter::Open(const std::string& path) {
  if (file_) (void)Close();
  schemas_.clear();
  channels_.clear();
  durable_channel_messages_.clear();
  chunk_index_.clear();
  chunks_.clear();
  index_offsets_.clear();
  metadata_.clear();
  attachments_.clear();
  chunk_.clear();
  chunk_messages_ = 0;
  durable_ = {};
  total_messages_ = first_log_time_ = last_log_time_ = last_flush_log_time_ = 0;
  offset_ = durable_offset_ = reserved_end_ = summary_bytes_ = 0;
  failed_ = closing_ = write_failed_ = false;
  reserving_ = true;
  failure_.clear();
  path_ = path;
  if (chunked()) {
    if (options_.compression == McapCompression::kZstd && !zstd_) zstd_ = ZSTD_createCCtx();
    if (options_.compression == McapCompression::kZstd && !zstd_)
      return Status::Error("McapWriter: cannot create a zstd compression context for '" + path + "'");
    chunk_.reserve(options_.chunk_bytes + kStdioBufferBytes);
    compressed_.resize(ZSTD_compressBound(chunk_.capacity()));
    chunks_.reserve(kChunksReservedAtOnce);
    index_offsets_.reserve(kChunksReservedAtOnce * 4);
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    return Status::Error("McapWriter: cannot open '" + path + "' for writing: " + std::strerror(errno));
  }
  if (!stdio_buffer_) stdio_buffer_ = std::make_unique<char[]>(kStdioBufferBytes);
  std::setvbuf(file_, stdio_buffer_.get(), _IOFBF, kStdioBufferBytes);
  scratch_.clear();
  Buf b(scratch_);
  b.Raw(std::string_view(reinterpret_cast<const char*>(kMagic), sizeof kMagic));
  const std::size_t r = b.Begin(kOpHeader);
  b.Str(options_.profile);
  b.Str(kLibrary);
  b.End(r);
  Status st = WriteScratch();
  if (!st) {
    std::fclose(file_);
    file_ = nullptr;
  }
  return st;
}

std::uint16_t McapWriter::AddSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (!file_ || schemas_.size() >= kMaxIds || name.size() > kMaxU32 || encoding.size() > kMaxU32 ||
      data.size() > kMaxU32) {
    return 0;
  }
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  scratch_.clear();
  Buf b(scratch_);
  AppendSchema(b, id, name, encoding, data);
  const std::uint64_t record = scratch_.size();
  if (!WriteScratch()) return 0;
  summary_bytes_ += record;
  schemas_.push_back({std::string(name), std::string(encoding), std::string(data)});
  return id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (!file_ || channels_.size() >= kMaxIds || schema_id > schemas_.size() || topic.size() > kMaxU32 ||
      message_encoding.size() > kMaxU32) {
    return 0;
  }
  std::uint64_t metadata_bytes = 0;
  for (const auto& [key, value] : metadata) metadata_bytes += 8 + key.size() + value.size();
  if (metadata_bytes > kMaxU32) return 0;
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  scratch_.clear();
  Buf b(scratch_);
  AppendChannel(b, id, schema_id, topic, message_encoding, metadata);
  const std::uint64_t record = scratch_.size();
  if (!WriteScratch()) return 0;
  summary_bytes_ += record + 2 + 8 + kIndexOffsetBytes;  // its record, its statistics count
  channels_.push_back({schema_id, std::string(topic), std::string(message_encoding), metadata, 0});
  durable_channel_messages_.push_back(0);
  if (chunked()) {
    chunk_index_.emplace_back();
    chunk_index_.back().reserve(kIndexEntriesReserved);
  }
  return id;
}

Status McapWriter::AddMetadata(std::string_view name, const std::map<std::string, std::string>& metadata) {
  if (!file_) return Status::Error("McapWriter::AddMetadata: no file open");
  if (failed_) return Status::Error(failure_);
  std::uint64_t bytes = name.size();
  for (const auto& [key, value] : metadata) bytes += 8 + key.size() + value.size();
  if (bytes > kMaxU32) return Status::Error("McapWriter::AddMetadata: '" + std::string(name) + "' is over 4 GiB");
  scratch_.clear();
  Buf b(scratch_);
  const std::size_t r = b.Begin(kOpMetadata);
  b.Str(name);
  AppendMap(b, metadata);
  b.End(r);
  RecordInfo info{offset_, scratch_.size(), 0, 0, 0, std::string(name), {}};
  if (Status st = WriteScratch(); !st) return st;
  summary_bytes_ += kRecordIndexBytes + name.size();
  metadata_.push_back(std::move(info));
  return {};
}

Status McapWriter::AddAttachment(std::string_view name, std::string_view media_type, std::string_view data,
                                 std::int64_t log_time_ns, std::int64_t create_time_ns) {
  if (!file_) return Status::Error("McapWriter::AddAttachment: no file open");
  if (failed_) return Status::Error(failure_);
  if (name.size() > kMaxU32 || media_type.size() > kMaxU32)
    return Status::Error("McapWriter::AddAttachment: a name or media type over 4 GiB");
  scratch_.clear();
  Buf b(scratch_);
  const std::size_t r = b.Begin(kOpAttachment);
  b.U64(ToTimestamp(log_time_ns));
  b.U64(ToTimestamp(create_time_ns));
  b.Str(name);
  b.Str(media_type);
  b.U64(data.size());
  b.Raw(data);
  b.U32(Crc32(scratch_.data() + r + 9, scratch_.size() - r - 9));  // over the fields before it
  b.End(r);
  RecordInfo info{offset_,     scratch_.size(),   ToTimestamp(log_time_ns), ToTimestamp(create_time_ns),
                  data.size(), std::string(name), std::string(media_type)};
  if (Status st = WriteScratch(); !st) return st;
  summary_bytes_ += kRecordIndexBytes + name.size() + media_type.size();
  attachments_.push_back(std::move(info));
  return {};
}

std::uint64_t McapWriter::OpenChunkBound() const noexcept {
  if (chunk_messages_ == 0) return 0;
  return kChunkHeaderBytes + ZSTD_compressBound(chunk_.size()) + 16 * chunk_messages_ + (9 + 2 + 4) * channels_.size();
}

Status McapWriter::WriteChunk() {
  if (chunk_messages_ == 0) return {};
  const unsigned char* records = chunk_.data();
  std::size_t records_size = chunk_.size();
  if (options_.compression == McapCompression::kZstd) {
    const std::size_t bound = ZSTD_compressBound(chunk_.size());
    if (compressed_.size() < bound) compressed_.resize(bound);  // a message larger than a chunk
    const std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), compressed_.data(), compressed_.size(),
                                            chunk_.data(), chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(n))
      return Broken(Status::Error("McapWriter: cannot compress a chunk of '" + path_ + "': " + ZSTD_getErrorName(n)));
    records = compressed_.data();
    records_size = n;
  }
  const std::string_view compression = CompressionName(options_.compression);
  unsigned char h[kChunkHeaderBytes];
  const std::size_t header_size = kChunkHeaderBytes - 4 + compression.size();
  const std::uint64_t content = header_size - 9 + records_size;
  unsigned char* p = h;
  *p++ = kOpChunk;
  PutLe(p, content, 8), p += 8;
  PutLe(p, chunk_start_time_, 8), p += 8;
  PutLe(p, chunk_end_time_, 8), p += 8;
  PutLe(p, chunk_.size(), 8), p += 8;
  PutLe(p, Crc32(chunk_.data(), chunk_.size()), 4), p += 4;
  PutLe(p, compression.size(), 4), p += 4;
  std::memcpy(p, compression.data(), compression.size()), p += compression.size();
  PutLe(p, records_size, 8);

  // The Message Index records, one per channel with messages in the chunk, after it.
  const std::uint64_t chunk_offset = offset_;
  const std::uint64_t chunk_length = header_size + records_size;
  const std::size_t first_index_offset = index_offsets_.size();
  index_records_.clear();
  Buf b(index_records_);
  for (std::size_t c = 0; c < chunk_index_.size(); ++c) {
    std::vector<IndexEntry>& entries = chunk_index_[c];
    if (entries.empty()) continue;
    if (index_offsets_.size() == index_offsets_.capacity()) index_offsets_.reserve(2 * index_offsets_.capacity());
    index_offsets_.push_back({static_cast<std::uint16_t>(c + 1), chunk_offset + chunk_length + b.size()});
    const std::size_t r = b.Begin(kOpMessageIndex);
    b.U16(static_cast<std::uint16_t>(c + 1));
    b.U32(static_cast<std::uint32_t>(16 * entries.size()));
    for (const IndexEntry& e : entries) {
      b.U64(e.log_time);
      b.U64(e.offset);
    }
    b.End(r);
    entries.clear();
  }
  if (Status st = WriteBytes(h, header_size); !st) return st;
  if (Status st = WriteBytes(records, records_size); !st) return st;
  if (Status st = WriteBytes(index_records_.data(), index_records_.size()); !st) return st;
  if (chunks_.size() == chunks_.capacity()) chunks_.reserve(chunks_.size() + kChunksReservedAtOnce);
  chunks_.push_back({chunk_start_time_, chunk_end_time_, chunk_offset, chunk_length, index_records_.size(),
                     records_size, chunk_.size(), first_index_offset, index_offsets_.size() - first_index_offset});
  summary_bytes_ += kChunkIndexBytes + kIndexOffsetBytes * (index_offsets_.size() - first_index_offset);
  chunk_.clear();
  chunk_messages_ = 0;
  return {};
}

Status McapWriter::Write(std::uint16_t channel_id, std::uint32_t sequence, std::int64_t log_time_ns,
                         std::int64_t publish_time_ns, std::span<const std::byte> data) {
  if (!file_) return Status::Error("McapWriter::Write: no file open");
  if (channel_id == 0 || channel_id > channels_.size()) {
    return Status::Error("McapWriter::Write: unknown channel " + std::to_string(channel_id) + " in '" + path_ + "'");
  }
  if (failed_) return Status::Error(failure_);
  std::uint64_t log_time = ToTimestamp(log_time_ns);
  if (total_messages_ > 0 && log_time < last_log_time_) log_time = last_log_time_;

  unsigned char* h = message_header_;
  h[0] = kOpMessage;
  PutLe(h + 1, 2 + 4 + 8 + 8 + static_cast<std::uint64_t>(data.size()), 8);
  PutLe(h + 9, channel_id, 2);
  PutLe(h + 11, sequence, 4);
  PutLe(h + 15, log_time, 8);
  PutLe(h + 23, ToTimestamp(publish_time_ns), 8);
  const std::uint64_t record = sizeof message_header_ + data.size();
  if (chunked()) {
    // Room first: the open chunk with this message, and the summary, must fit in what is kept.
    if (Status st = Reserve(OpenChunkBound() + ZSTD_compressBound(record) + 16 + kChunkHeaderBytes); !st) return st;
    if (chunk_messages_ == 0) chunk_start_time_ = log_time;
    chunk_end_time_ = log_time;
    std::vector<IndexEntry>& entries = chunk_index_[channel_id - 1];
    entries.push_back({log_time, chunk_.size()});
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    chunk_.insert(chunk_.end(), h, h + sizeof message_header_);
    chunk_.insert(chunk_.end(), bytes, bytes + data.size());
    ++chunk_messages_;
  } else {
    // Room first, so that a full disk never cuts a record in two.
    if (Status st = Reserve(record); !st) return st;
    if (Status st = WriteBytes(h, sizeof message_header_); !st) return st;
    if (Status st = WriteBytes(data.data(), data.size()); !st) return st;
  }

  if (total_messages_ == 0) {
    first_log_time_ = log_time;
    last_flush_log_time_ = log_time;
  }
  last_log_time_ = log_time;
  ++total_messages_;
  ++channels_[channel_id - 1].messages;

  const bool chunk_full = chunked() && chunk_.size() >= options_.chunk_bytes;
  if (options_.flush_period_ns <= 0 || chunk_full ||
      log_time - last_flush_log_time_ >= static_cast<std::uint64_t>(options_.flush_period_ns)) {
    last_flush_log_time_ = log_time;
    return Flush();
  }
  return {};
}

Status McapWriter::Write(std::uint16_t channel_id, std::uint32_t sequence, std::int64_t log_time_ns,
                         std::int64_t publish_time_ns, std::string_view data) {
  return Write(channel_id, sequence, log_time_ns, publish_time_ns,
               std::as_bytes(std::span<const char>(data.data(), data.size())));
}

Status McapWriter::Flush() {
  if (!file_) return {};
  if (failed_) return Status::Error(failure_);
  if (Status st = WriteChunk(); !st) return st;
  if (std::fflush(file_) != 0) {
    write_failed_ = true;
    return Broken(Fail("flush", errno));
  }
  if (options_.sync_on_flush && ::fdatasync(::fileno(file_)) != 0) return Broken(Fail("fdatasync", errno));
  durable_offset_ = offset_;
  durable_ = {total_messages_,  first_log_time_,     last_log_time_,       chunks_.size(),
              metadata_.size(), attachments_.size(), index_offsets_.size()};
  for (std::size_t i = 0; i < channels_.size(); ++i) durable_channel_messages_[i] = channels_[i].messages;
  return {};
}

Status McapWriter::Close() {
  if (!file_) return {};
  closing_ = true;
  Status first_failure = failed_ ? Status::Error(failure_) : Status();
  if (write_failed_) {
    // A write failed although space was kept (a file system that cannot allocate ahead, a file
    // size limit): what stdio still holds is dropped and the file cut back to the last flush,
    // a record boundary, before the summary; the counters go back to what that flush saw.
    __fpurge(file_);
    offset_ = durable_offset_;
    total_messages_ = durable_.total;
    first_log_time_ = durable_.first_log_time;
    last_log_time_ = durable_.last_log_time;
    chunks_.resize(durable_.chunks);
    metadata_.resize(durable_.metadata);
    attachments_.resize(durable_.attachments);
    index_offsets_.resize(durable_.index_offsets);
    for (std::size_t i = 0; i < channels_.size(); ++i) channels_[i].messages = durable_channel_messages_[i];
    chunk_.clear();
    chunk_messages_ = 0;
    if (::ftruncate(::fileno(file_), static_cast<off_t>(offset_)) != 0 ||
        ::fseeko(file_, static_cast<off_t>(offset_), SEEK_SET) != 0) {
      std::fclose(file_);
      file_ = nullptr;
      closing_ = false;
      return first_failure;
    }
  }
  failed_ = false;  // the open chunk, the summary and footer go into the space kept
  Status st = WriteChunk();
  if (!st) {  // the open chunk is lost: its messages leave the counts
    total_messages_ = durable_.total;
    last_log_time_ = durable_.last_log_time;
    for (std::size_t i = 0; i < channels_.size(); ++i) channels_[i].messages = durable_channel_messages_[i];
    failed_ = false;
  }
  scratch_.clear();
  Buf b(scratch_);
  std::size_t r = b.Begin(kOpDataEnd);
  b.U32(0);  // data_section_crc: not computed
  b.End(r);
  if (Status s = WriteScratch(); st && !s) st = std::move(s);

  // Summary section: records grouped by opcode.
  const std::uint64_t summary_start = offset_;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  Group groups[6];
  int n_groups = 0;
  auto group = [&](std::uint8_t op, std::size_t begin) {
    if (b.size() > begin) groups[n_groups++] = {op, summary_start + begin, b.size() - begin};
  };
  std::size_t begin = b.size();
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    const SchemaInfo& s = schemas_[i];
    AppendSchema(b, static_cast<std::uint16_t>(i + 1), s.name, s.encoding, s.data);
  }
  group(kOpSchema, begin);
  begin = b.size();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const ChannelInfo& c = channels_[i];
    AppendChannel(b, static_cast<std::uint16_t>(i + 1), c.schema_id, c.topic, c.message_encoding, c.metadata);
  }
  group(kOpChannel, begin);
  begin = b.size();
  r = b.Begin(kOpStatistics);
  b.U64(total_messages_);
  b.U16(static_cast<std::uint16_t>(schemas_.size()));
  b.U32(static_cast<std::uint32_t>(channels_.size()));
  b.U32(static_cast<std::uint32_t>(attachments_.size()));
  b.U32(static_cast<std::uint32_t>(metadata_.size()));
  b.U32(static_cast<std::uint32_t>(chunks_.size()));
  b.U64(total_messages_ ? first_log_time_ : 0);
  b.U64(total_messages_ ? last_log_time_ : 0);
  const std::size_t counts = b.BeginLength();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].messages == 0) continue;
    b.U16(static_cast<std::uint16_t>(i + 1));
    b.U64(channels_[i].messages);
  }
  b.EndLength(counts);
  b.End(r);
  group(kOpStatistics, begin);
  begin = b.size();
  for (const ChunkInfo& c : chunks_) {
    r = b.Begin(kOpChunkIndex);
    b.U64(c.start_time);
    b.U64(c.end_time);
    b.U64(c.offset);
    b.U64(c.length);
    const std::size_t m = b.BeginLength();
    for (std::size_t k = c.first_index_offset; k < c.first_index_offset + c.index_offset_count; ++k) {
      b.U16(index_offsets_[k].channel);
      b.U64(index_offsets_[k].offset);
    }
    b.EndLength(m);
    b.U64(c.index_length);
    b.Str(CompressionName(options_.compression));
    b.U64(c.compressed_size);
    b.U64(c.uncompressed_size);
    b.End(r);
  }
  group(kOpChunkIndex, begin);
  begin = b.size();
  for (const RecordInfo& a : attachments_) {
    r = b.Begin(kOpAttachmentIndex);
    b.U64(a.offset);
    b.U64(a.length);
    b.U64(a.log_time);
    b.U64(a.create_time);
    b.U64(a.data_size);
    b.Str(a.name);
    b.Str(a.media_type);
    b.End(r);
  }
  group(kOpAttachmentIndex, begin);
  begin = b.size();
  for (const RecordInfo& m : metadata_) {
    r = b.Begin(kOpMetadataIndex);
    b.U64(m.offset);
    b.U64(m.length);
    b.Str(m.name);
    b.End(r);
  }
  group(kOpMetadataIndex, begin);

  // Summary Offset section, then the Footer (its CRC covers everything from summary_start up to
  // and including summary_offset_start) and the magic.
  const std::uint64_t summary_offset_start = summary_start + b.size();
  for (int i = 0; i < n_groups; ++i) {
    r = b.Begin(kOpSummaryOffset);
    b.U8(groups[i].op);
    b.U64(groups[i].start);
    b.U64(groups[i].length);
    b.End(r);
  }
  b.U8(kOpFooter);
  b.U64(8 + 8 + 4);  // content length, known up front: the CRC covers it
  b.U64(summary_start);
  b.U64(summary_offset_start);
  b.U32(Crc32(scratch_.data(), scratch_.size()));
  b.Raw(std::string_view(reinterpret_cast<const char*>(kMagic), sizeof kMagic));
  if (Status s = WriteScratch(); st && !s) st = std::move(s);

  if (std::fflush(file_) != 0 && st) st = Fail("flush", errno);
  // The space kept beyond the end goes back to the file system.
  if (reserved_end_ > offset_ && ::ftruncate(::fileno(file_), static_cast<off_t>(offset_)) != 0 && st)
    st = Fail("truncate", errno);
  if (std::fclose(file_) != 0 && st) st = Fail("close", errno);
  file_ = nullptr;
  closing_ = false;
  if (!first_failure) return first_failure;  // the recording ended early; the file is valid up to there
  return st;
}

std::uint64_t McapWriter::MessageCount(std::uint16_t channel_id) const noexcept {
  if (channel_id == 0 || channel_id > channels_.size()) return 0;
  return channels_[channel_id - 1].messages;
}

}  // namespace hil::record
