#include "rig/record/mcap_reader.hpp"

#include "rig/record/mcap_format.hpp"

#include <lz4frame.h>
#include <sys/stat.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace hil::record {
namespace {

using namespace mcap;  // kMagic and the opcodes (rig/record/mcap_format.hpp)

constexpr std::uint64_t kRecordHeaderBytes = 9;   // opcode u8, length u64
constexpr std::uint64_t kMessageFixedBytes = 22;  // channel u16, sequence u32, two u64 times

std::uint64_t GetLe(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::string Hex(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%02X", v);
  return b;
}

// Little-endian fields of a record's content, never reading past its end.
class Cursor {
 public:
  explicit Cursor(const std::string& s) : p_(reinterpret_cast<const unsigned char*>(s.data())), n_(s.size()) {}
  bool U16(std::uint16_t& v) { return Int(v, 2); }
  bool U32(std::uint32_t& v) { return Int(v, 4); }
  bool U64(std::uint64_t& v) { return Int(v, 8); }
  bool Skip(std::size_t n) {
    if (n > n_ - at_) return false;
    at_ += n;
    return true;
  }
  bool Str(std::string& out) {  // uint32 byte length + bytes (String and Bytes)
    std::uint32_t len = 0;
    if (!U32(len) || len > n_ - at_) return false;
    out.assign(reinterpret_cast<const char*>(p_ + at_), len);
    at_ += len;
    return true;
  }
  std::size_t at() const { return at_; }
  std::size_t left() const { return n_ - at_; }

 private:
  template <typename T>
  bool Int(T& v, int bytes) {
    if (n_ - at_ < static_cast<std::size_t>(bytes)) return false;
    v = static_cast<T>(GetLe(p_ + at_, bytes));
    at_ += static_cast<std::size_t>(bytes);
    return true;
  }
  const unsigned char* p_;
  std::size_t n_;
  std::size_t at_ = 0;
};

}  // namespace

McapReader::~McapReader() {
  Close();
  ZSTD_freeDCtx(static_cast<ZSTD_DCtx*>(zstd_));
}

void McapReader::Close() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

bool McapReader::Corrupt(std::uint64_t at, const std::string& what) {
  status_ = Status::Error("'" + path_ + "': corrupt MCAP at byte offset " + std::to_string(at) + ": " + what);
  ended_ = true;
  return false;
}

bool McapReader::Cut() {
  truncated_ = true;
  ended_ = true;
  return false;
}

Status McapReader::Open(const std::string& path) {
  Close();
  path_ = path;
  size_ = limit_ = offset_ = 0;
  closed_ = truncated_ = ended_ = false;
  status_ = Status();
  profile_.clear();
  library_.clear();
  schemas_.clear();
  channels_.clear();
  metadata_.clear();
  attachments_.clear();
  chunk_.clear();
  chunk_messages_.clear();
  chunk_next_ = 0;
  chunks_ = 0;

  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) return status_ = Status::Error("cannot open '" + path + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(::fileno(file_), &st) != 0 || !S_ISREG(st.st_mode)) {
    Close();
    return status_ = Status::Error(
               "cannot open '" + path +
               "': " + (S_ISDIR(st.st_mode) ? std::string("it is a directory") : std::string("not a regular file")));
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
  const auto not_mcap = [&](const std::string& why) {
    Close();
    ended_ = true;
    return status_ = Status::Error("'" + path + "' is not an MCAP file: " + why);
  };
  if (size_ == 0) return not_mcap("it is empty");
  unsigned char head[sizeof kMagic] = {};
  const std::size_t got = std::fread(head, 1, sizeof head, file_);
  if (std::memcmp(head, kMagic, got) != 0 || got == 0)
    return not_mcap("it does not begin with the MCAP magic (0x89 \"MCAP0\" CR LF)");
  if (got < sizeof kMagic) {  // a prefix of the magic: cut before the Header
    offset_ = got;
    Cut();
    return status_;
  }
  offset_ = sizeof kMagic;
  // The closing magic (a writer that finished) makes any record running past it corruption.
  if (size_ >= 2 * sizeof kMagic) {
    unsigned char tail[sizeof kMagic] = {};
    if (::fseeko(file_, static_cast<off_t>(size_ - sizeof kMagic), SEEK_SET) == 0 &&
        std::fread(tail, 1, sizeof tail, file_) == sizeof tail && std::memcmp(tail, kMagic, sizeof kMagic) == 0)
      closed_ = true;
    if (::fseeko(file_, static_cast<off_t>(offset_), SEEK_SET) != 0)
      return status_ = Status::Error("cannot read '" + path + "': " + std::strerror(errno));
  }
  limit_ = closed_ ? size_ - sizeof kMagic : size_;

  std::uint8_t op = 0;
  std::uint64_t length = 0;
  const std::uint64_t at = offset_;
  switch (ReadRecordHeader(op, length)) {
    case Read::kOk:
      break;
    case Read::kEnd:
    case Read::kCut:
      Cut();
      return status_;
    case Read::kError:
      return status_;
  }
  if (op != kOpHeader) {
    Corrupt(at, "the first record has opcode " + Hex(op) + ", expected a Header (0x01)");
    return status_;
  }
  if (!ReadBody(length, body_)) return status_;
  ParseHeader(body_, at);
  return status_;
}

McapReader::Read McapReader::ReadRecordHeader(std::uint8_t& op, std::uint64_t& length) {
  const std::uint64_t at = offset_;
  if (at >= limit_) {
    if (closed_) {
      Corrupt(at, "the data section ends without a Data End or Footer record");
      return Read::kError;
    }
    return Read::kEnd;
  }
  if (limit_ - at < kRecordHeaderBytes) {
    if (closed_) {
      Corrupt(at, "a record header runs past the end of the records");
      return Read::kError;
    }
    return Read::kCut;
  }
  unsigned char h[kRecordHeaderBytes];
  if (std::fread(h, 1, sizeof h, file_) != sizeof h) {
    if (std::ferror(file_)) {
      status_ = Status::Error("cannot read '" + path_ + "': " + std::strerror(errno));
      ended_ = true;
      return Read::kError;
    }
    return Read::kCut;  // the file shrank while we read it
  }
  op = h[0];
  length = GetLe(h + 1, 8);
  const std::uint64_t left = limit_ - at - kRecordHeaderBytes;
  if (length > left) {
    if (closed_ || length > kMaxCutRecordBytes) {
      Corrupt(at, "record (opcode " + Hex(op) + ") claims " + std::to_string(length) + " bytes, but only " +
                      std::to_string(left) + " follow");
      return Read::kError;
    }
    return Read::kCut;
  }
  offset_ += kRecordHeaderBytes;
  return Read::kOk;
}

bool McapReader::ReadBody(std::uint64_t length, std::string& into) {
  // length <= the bytes left in the file (checked by ReadRecordHeader): no huge allocation.
  into.resize(static_cast<std::size_t>(length));
  if (length != 0 && std::fread(into.data(), 1, into.size(), file_) != into.size()) {
    if (std::ferror(file_)) {
      status_ = Status::Error("cannot read '" + path_ + "': " + std::strerror(errno));
      ended_ = true;
      return false;
    }
    return Cut();
  }
  offset_ += length;
  return true;
}

bool McapReader::Skip(std::uint64_t length) {
  if (::fseeko(file_, static_cast<off_t>(length), SEEK_CUR) != 0) {
    status_ = Status::Error("cannot read '" + path_ + "': " + std::strerror(errno));
    ended_ = true;
    return false;
  }
  offset_ += length;
  return true;
}

bool McapReader::ParseHeader(const std::string& body, std::uint64_t at) {
  Cursor c(body);
  if (!c.Str(profile_) || !c.Str(library_)) return Corrupt(at, "a Header record whose strings overrun it");
  return true;
}

bool McapReader::ParseSchema(const std::string& body, std::uint64_t at) {
  Cursor c(body);
  McapSchema s;
  if (!c.U16(s.id) || !c.Str(s.name) || !c.Str(s.encoding) || !c.Str(s.data))
    return Corrupt(at, "a Schema record whose fields overrun it");
  if (s.id == 0) return Corrupt(at, "a Schema record with ID 0 (reserved: no schema)");
  schemas_[s.id] = std::move(s);
  return true;
}

bool McapReader::ParseChannel(const std::string& body, std::uint64_t at) {
  Cursor c(body);
  McapChannel ch;
  std::uint32_t map_bytes = 0;
  if (!c.U16(ch.id) || !c.U16(ch.schema_id) || !c.Str(ch.topic) || !c.Str(ch.message_encoding) || !c.U32(map_bytes) ||
      map_bytes > c.left())
    return Corrupt(at, "a Channel record whose fields overrun it");
  const std::size_t map_end = c.at() + map_bytes;
  while (c.at() < map_end) {
    std::string k, v;
    if (!c.Str(k) || !c.Str(v) || c.at() > map_end)
      return Corrupt(at, "a Channel record whose metadata overrun their map");
    ch.metadata[std::move(k)] = std::move(v);
  }
  if (ch.schema_id != 0 && schemas_.find(ch.schema_id) == schemas_.end())
    return Corrupt(at, "channel " + std::to_string(ch.id) + " ('" + ch.topic + "') names schema " +
                           std::to_string(ch.schema_id) + ", which no Schema record before it defines");
  channels_[ch.id] = std::move(ch);
  return true;
}

bool McapReader::ParseMetadata(const std::string& body, std::uint64_t at) {
  Cursor c(body);
  McapMetadata m;
  std::uint32_t map_bytes = 0;
  if (!c.Str(m.name) || !c.U32(map_bytes) || map_bytes > c.left())
    return Corrupt(at, "a Metadata record whose fields overrun it");
  const std::size_t map_end = c.at() + map_bytes;
  while (c.at() < map_end) {
    std::string k, v;
    if (!c.Str(k) || !c.Str(v) || c.at() > map_end) return Corrupt(at, "a Metadata record whose map overruns it");
    m.metadata[std::move(k)] = std::move(v);
  }
  metadata_.push_back(std::move(m));
  return true;
}

bool McapReader::ParseAttachment(const std::string& body, std::uint64_t at) {
  Cursor c(body);
  McapAttachment a;
  std::uint64_t size = 0;
  if (!c.U64(a.log_time_ns) || !c.U64(a.create_time_ns) || !c.Str(a.name) || !c.Str(a.media_type) || !c.U64(size) ||
      size > c.left() || c.left() - size != 4)
    return Corrupt(at, "an Attachment record whose fields overrun it");
  a.data.assign(body.data() + c.at(), static_cast<std::size_t>(size));
  (void)c.Skip(static_cast<std::size_t>(size));
  std::uint32_t crc = 0;
  (void)c.U32(crc);
  if (crc != 0) {
    const auto got = static_cast<std::uint32_t>(
        ::crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size() - 4)));
    if (got != crc) return Corrupt(at, "an Attachment ('" + a.name + "') that fails its CRC");
  }
  attachments_.push_back(std::move(a));
  return true;
}

bool McapReader::OpenChunk(std::uint64_t at) {
  Cursor c(body_);
  std::uint64_t start = 0, end = 0, size = 0, records = 0;
  std::uint32_t crc = 0;
  std::string compression;
  if (!c.U64(start) || !c.U64(end) || !c.U64(size) || !c.U32(crc) || !c.Str(compression) || !c.U64(records) ||
      records != c.left())
    return Corrupt(at, "a Chunk record whose fields overrun it");
  if (size > kMaxChunkBytes)
    return Corrupt(at, "a Chunk of " + std::to_string(size) + " uncompressed bytes (at most " +
                           std::to_string(kMaxChunkBytes) + ")");
  const char* in = body_.data() + c.at();
  const auto in_size = static_cast<std::size_t>(records);
  // Before the chunk's size is allocated: a frame that declares its content size (zstd and lz4
  // writers do, this rig's and @mcap/core's) must declare the chunk's.
  if (compression == "zstd") {
    const unsigned long long declared = ZSTD_getFrameContentSize(in, in_size);
    if (declared == ZSTD_CONTENTSIZE_ERROR) return Corrupt(at, "a zstd Chunk that is not a zstd frame");
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != size)
      return Corrupt(at, "a zstd Chunk whose frame holds " + std::to_string(declared) + " bytes, not the " +
                             std::to_string(size) + " it says");
  }
  chunk_.resize(static_cast<std::size_t>(size));
  if (compression.empty()) {
    if (records != size)
      return Corrupt(at, "an uncompressed Chunk of " + std::to_string(records) + " bytes that says it has " +
                             std::to_string(size));
    std::memcpy(chunk_.data(), in, in_size);
  } else if (compression == "zstd") {
    if (!zstd_) zstd_ = ZSTD_createDCtx();
    const std::size_t n =
        ZSTD_decompressDCtx(static_cast<ZSTD_DCtx*>(zstd_), chunk_.data(), chunk_.size(), in, in_size);
    if (ZSTD_isError(n))
      return Corrupt(at, std::string("a zstd Chunk that does not decompress: ") + ZSTD_getErrorName(n));
    if (n != size)
      return Corrupt(at, "a zstd Chunk of " + std::to_string(n) + " bytes that says it has " + std::to_string(size));
  } else if (compression == "lz4") {
    LZ4F_dctx* d = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&d, LZ4F_VERSION)))
      return Corrupt(at, "no lz4 decompression context");
    std::size_t out_at = 0, in_at = 0;
    std::size_t hint = 1;
    while (hint != 0 && in_at < in_size) {
      std::size_t out_n = chunk_.size() - out_at, in_n = in_size - in_at;
      hint = LZ4F_decompress(d, chunk_.data() + out_at, &out_n, in + in_at, &in_n, nullptr);
      if (LZ4F_isError(hint)) {
        const std::string why = LZ4F_getErrorName(hint);
        LZ4F_freeDecompressionContext(d);
        return Corrupt(at, "an lz4 Chunk that does not decompress: " + why);
      }
      out_at += out_n;
      in_at += in_n;
      if (out_n == 0 && in_n == 0) break;  // no progress: the output is full
    }
    LZ4F_freeDecompressionContext(d);
    if (out_at != size || hint != 0)
      return Corrupt(
          at, "an lz4 Chunk of at least " + std::to_string(out_at) + " bytes that says it has " + std::to_string(size));
  } else {
    return Corrupt(at, "a Chunk compressed with '" + compression + "' (this reader knows zstd, lz4 and none)");
  }
  if (crc != 0) {
    const auto got = static_cast<std::uint32_t>(
        ::crc32(0, reinterpret_cast<const Bytef*>(chunk_.data()), static_cast<uInt>(chunk_.size())));
    if (got != crc) return Corrupt(at, "a Chunk whose records fail their CRC");
  }
  // Its records: schemas and channels now, messages indexed for NextInChunk.
  chunk_messages_.clear();
  chunk_next_ = 0;
  chunk_offset_ = at;
  ++chunks_;
  std::size_t pos = 0;
  while (pos < chunk_.size()) {
    if (chunk_.size() - pos < kRecordHeaderBytes) return Corrupt(at, "a Chunk whose last record is cut");
    const auto* p = reinterpret_cast<const unsigned char*>(chunk_.data() + pos);
    const std::uint8_t op = p[0];
    const std::uint64_t length = GetLe(p + 1, 8);
    if (length > chunk_.size() - pos - kRecordHeaderBytes)
      return Corrupt(at, "a record in a Chunk (opcode " + Hex(op) + ") that runs past the chunk");
    const std::size_t content = pos + kRecordHeaderBytes;
    switch (op) {
      case kOpMessage: {
        if (length < kMessageFixedBytes)
          return Corrupt(at, "a Message record in a Chunk of " + std::to_string(length) + " bytes (at least 22)");
        const auto channel = static_cast<std::uint16_t>(GetLe(p + 9, 2));
        if (channels_.find(channel) == channels_.end())
          return Corrupt(at, "a Message in a Chunk on channel " + std::to_string(channel) +
                                 ", which no Channel record before it defines");
        chunk_messages_.push_back({GetLe(p + 15, 8), content, length});
        break;
      }
      case kOpSchema:
        if (!ParseSchema(chunk_.substr(content, static_cast<std::size_t>(length)), at)) return false;
        break;
      case kOpChannel:
        if (!ParseChannel(chunk_.substr(content, static_cast<std::size_t>(length)), at)) return false;
        break;
      default:
        if (op == 0x00 || (op > kOpLastDefined && op < 0x80))
          return Corrupt(at, "invalid opcode " + Hex(op) + " in a Chunk");
        break;  // another record in a chunk: skipped by its length
    }
    pos = content + static_cast<std::size_t>(length);
  }
  std::stable_sort(chunk_messages_.begin(), chunk_messages_.end(),
                   [](const ChunkMessage& a, const ChunkMessage& b) { return a.log_time < b.log_time; });
  return true;
}

bool McapReader::NextInChunk(McapMessage& out) {
  if (chunk_next_ >= chunk_messages_.size()) return false;
  const ChunkMessage& m = chunk_messages_[chunk_next_++];
  const auto* f = reinterpret_cast<const unsigned char*>(chunk_.data() + m.at);
  out.channel_id = static_cast<std::uint16_t>(GetLe(f, 2));
  out.sequence = static_cast<std::uint32_t>(GetLe(f + 2, 4));
  out.log_time_ns = GetLe(f + 6, 8);
  out.publish_time_ns = GetLe(f + 14, 8);
  out.offset = chunk_offset_;
  out.data.assign(chunk_.data() + m.at + kMessageFixedBytes, static_cast<std::size_t>(m.length - kMessageFixedBytes));
  return true;
}

bool McapReader::Next(McapMessage& out) {
  if (ended_ || !file_) return false;
  if (NextInChunk(out)) return true;
  for (;;) {
    const std::uint64_t at = offset_;
    std::uint8_t op = 0;
    std::uint64_t length = 0;
    switch (ReadRecordHeader(op, length)) {
      case Read::kOk:
        break;
      case Read::kEnd:  // the records end at a record boundary, but without Data End
      case Read::kCut:
        return Cut();
      case Read::kError:
        return false;
    }
    switch (op) {
      case kOpMessage: {
        if (length < kMessageFixedBytes)
          return Corrupt(at, "a Message record of " + std::to_string(length) + " bytes (at least 22)");
        unsigned char f[kMessageFixedBytes];
        if (std::fread(f, 1, sizeof f, file_) != sizeof f) return Cut();
        offset_ += kMessageFixedBytes;
        out.channel_id = static_cast<std::uint16_t>(GetLe(f, 2));
        out.sequence = static_cast<std::uint32_t>(GetLe(f + 2, 4));
        out.log_time_ns = GetLe(f + 6, 8);
        out.publish_time_ns = GetLe(f + 14, 8);
        out.offset = at;
        if (channels_.find(out.channel_id) == channels_.end())
          return Corrupt(at, "a Message on channel " + std::to_string(out.channel_id) +
                                 ", which no Channel record before it defines");
        if (!ReadBody(length - kMessageFixedBytes, out.data)) return false;
        return true;
      }
      case kOpSchema:
        if (!ReadBody(length, body_) || !ParseSchema(body_, at)) return false;
        break;
      case kOpChannel:
        if (!ReadBody(length, body_) || !ParseChannel(body_, at)) return false;
        break;
      case kOpDataEnd:
      case kOpFooter:  // a footer without Data End: the data section ends all the same
        (void)Skip(length);
        ended_ = true;
        return false;
      case kOpHeader:
        return Corrupt(at, "a second Header record");
      case kOpMetadata:
        if (!ReadBody(length, body_) || !ParseMetadata(body_, at)) return false;
        break;
      case kOpAttachment:
        if (!ReadBody(length, body_) || !ParseAttachment(body_, at)) return false;
        break;
      case kOpChunk:
        if (!ReadBody(length, body_) || !OpenChunk(at)) return false;
        if (NextInChunk(out)) return true;
        break;
      default:
        if (op == 0x00 || (op > kOpLastDefined && op < 0x80)) return Corrupt(at, "invalid opcode " + Hex(op));
        if (!Skip(length)) return false;  // indexes, attachments, metadata, private records
        break;
    }
  }
}

}  // namespace hil::record
