#include "rig/record/can_channel.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "can_frames.h"
#include "hil_idl_text.hpp"
#include "interfaces/can/candump_log.hpp"
#include "interfaces/dds/cdr.hpp"
#include "rig/record/mcap_reader.hpp"

namespace hil::record {

CanBatcher::CanBatcher(std::int64_t period_ns) : period_ns_(period_ns) {
  if (period_ns <= 0) throw std::invalid_argument("CanBatcher: the period must be positive");
  open_.frames.reserve(kMaxFramesPerBatch);
}

std::optional<CanBatch> CanBatcher::Add(const can::CanFrame& frame) {
  const std::int64_t t = std::max<std::int64_t>(0, frame.stamp_ns);
  const std::int64_t start = t - t % period_ns_;
  std::optional<CanBatch> done;
  if (!open_.frames.empty() && (start != open_.period_start_ns || open_.frames.size() == kMaxFramesPerBatch)) {
    done.emplace(std::move(open_));
    open_ = CanBatch{};
    open_.frames.reserve(kMaxFramesPerBatch);
  }
  if (open_.frames.empty()) open_.period_start_ns = std::max(start, done ? done->period_start_ns : start);
  open_.frames.push_back(frame);
  open_.frames.back().stamp_ns = t;
  return done;
}

std::optional<CanBatch> CanBatcher::Finish() {
  if (open_.frames.empty()) return std::nullopt;
  CanBatch b = std::move(open_);
  open_ = CanBatch{};
  return b;
}

namespace {

// One log being read: its lines, its batcher, the batch due next.
class LogStream {
 public:
  LogStream(const CanLogSource& s, std::int64_t period_ns) : src_(s), in_(s.path), batcher_(period_ns) {
    if (!in_) throw std::runtime_error("cannot open the CAN log '" + s.path + "': " + std::strerror(errno));
    Advance();
  }
  const std::optional<CanBatch>& head() const { return head_; }
  std::uint64_t frames() const { return frames_; }
  void Advance() {
    head_.reset();
    can::CanFrame f;
    while (!head_ && std::getline(in_, line_)) {
      ++line_no_;
      if (line_.find_first_not_of(" \t\r") == std::string::npos) continue;
      if (!can::ParseCandumpLine(line_, f))
        throw std::runtime_error("'" + src_.path + "' line " + std::to_string(line_no_) + ": '" + line_.substr(0, 60) +
                                 "' is not a candump -l line");
      f.stamp_ns -= src_.offset_ns;
      ++frames_;
      head_ = batcher_.Add(f);
    }
    if (!head_ && !done_) {
      if (in_.bad()) throw std::runtime_error("'" + src_.path + "': read error after line " + std::to_string(line_no_));
      head_ = batcher_.Finish();
      done_ = true;
    }
  }

 private:
  CanLogSource src_;
  std::ifstream in_;
  std::string line_;
  std::uint64_t line_no_ = 0, frames_ = 0;
  CanBatcher batcher_;
  std::optional<CanBatch> head_;
  bool done_ = false;
};

hil_CanFrame ToIdl(const can::CanFrame& f) {
  hil_CanFrame o{};
  o.receive_time_ns = f.stamp_ns;
  o.extended = (f.id & can::kEffFlag) != 0 && !f.error;
  o.remote = (f.id & can::kRtrFlag) != 0 && !f.error;
  o.error = f.error;
  o.id = f.error      ? (can::kLinuxErrFlag | (f.id & can::kEffMask))
         : o.extended ? (f.id & can::kEffMask)
                      : (f.id & can::kSffMask);
  o.dlc = f.dlc > 8 ? 8 : f.dlc;
  for (int i = 0; i < o.dlc; ++i) o.data[i] = f.data[i];
  return o;
}

}  // namespace

Status AddCanChannels(const std::string& mcap_path, const std::vector<CanLogSource>& logs, std::int64_t period_ns,
                      CanChannelsResult* result, McapWriterOptions options) {
  const std::string tmp = mcap_path + ".can.tmp";
  const auto fail = [&](const std::string& why) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return Status::Error("adding the CAN bus to '" + mcap_path + "': " + why);
  };
  // Pass 1: what the recording holds besides messages.
  McapReader scan;
  if (Status st = scan.Open(mcap_path); !st) return fail(st.message());
  McapMessage m;
  while (scan.Next(m)) {
  }
  if (!scan.status()) return fail(scan.status().message());

  options.profile = scan.profile();
  McapWriter w(std::move(options));
  if (Status st = w.Open(tmp); !st) return fail(st.message());
  for (const McapMetadata& md : scan.metadata())
    if (Status st = w.AddMetadata(md.name, md.metadata); !st) return fail(st.message());
  for (const McapAttachment& a : scan.attachments())
    if (Status st = w.AddAttachment(a.name, a.media_type, a.data, static_cast<std::int64_t>(a.log_time_ns),
                                    static_cast<std::int64_t>(a.create_time_ns));
        !st)
      return fail(st.message());
  std::map<std::uint16_t, std::uint16_t> schema_id, channel_id;
  for (const auto& [id, s] : scan.schemas()) schema_id[id] = w.AddSchema(s.name, s.encoding, s.data);
  for (const auto& [id, c] : scan.channels()) {
    const std::uint16_t sid = c.schema_id == 0 ? 0 : schema_id.at(c.schema_id);
    channel_id[id] = w.AddChannel(sid, c.topic, c.message_encoding, c.metadata);
    if (channel_id[id] == 0) return fail("cannot add channel '" + c.topic + "'");
  }
  const std::uint16_t can_schema = w.AddSchema("hil::CanFrames", "omgidl", kCanFramesIdlText);
  std::vector<std::uint16_t> can_channel;
  for (const CanLogSource& s : logs) {
    if (s.bus.size() > 32) return fail("the bus name '" + s.bus + "' is longer than 32 characters");
    can_channel.push_back(w.AddChannel(can_schema, "can/" + s.bus, "cdr", {{"source", s.path}}));
    if (can_channel.back() == 0) return fail("cannot add channel 'can/" + s.bus + "'");
  }

  // Pass 2: the messages and the batches, by log time.
  CanChannelsResult r;
  try {
    std::vector<LogStream> streams;
    streams.reserve(logs.size());
    for (const CanLogSource& s : logs) streams.emplace_back(s, period_ns);
    McapReader in;
    if (Status st = in.Open(mcap_path); !st) return fail(st.message());
    bool have_m = in.Next(m);
    std::vector<std::uint64_t> seq(logs.size(), 0);
    std::vector<hil_CanFrame> frames(kMaxFramesPerBatch);
    dds::CdrWriter cdr;
    for (;;) {
      std::size_t next_log = logs.size();
      for (std::size_t i = 0; i < streams.size(); ++i)
        if (streams[i].head() &&
            (next_log == logs.size() || streams[i].head()->period_start_ns < streams[next_log].head()->period_start_ns))
          next_log = i;
      if (!have_m && next_log == logs.size()) break;
      if (have_m && (next_log == logs.size() ||
                     static_cast<std::int64_t>(m.log_time_ns) <= streams[next_log].head()->period_start_ns)) {
        if (Status st = w.Write(channel_id.at(m.channel_id), m.sequence, static_cast<std::int64_t>(m.log_time_ns),
                                static_cast<std::int64_t>(m.publish_time_ns), m.data);
            !st)
          return fail(st.message());
        ++r.messages;
        have_m = in.Next(m);
        continue;
      }
      const CanBatch& b = *streams[next_log].head();
      hil_CanFrames msg{};
      msg.seq = ++seq[next_log];
      msg.sample_time_ns = b.period_start_ns;
      msg.publish_time_ns = b.frames.back().stamp_ns;
      std::snprintf(msg.bus, sizeof msg.bus, "%s", logs[next_log].bus.c_str());
      for (std::size_t k = 0; k < b.frames.size(); ++k) frames[k] = ToIdl(b.frames[k]);
      msg.frames._buffer = frames.data();
      msg.frames._length = static_cast<std::uint32_t>(b.frames.size());
      msg.frames._maximum = static_cast<std::uint32_t>(frames.size());
      msg.frames._release = false;
      if (Status st = w.Write(can_channel[next_log], static_cast<std::uint32_t>(msg.seq), msg.sample_time_ns,
                              msg.publish_time_ns, cdr.Write(&msg, &hil_CanFrames_desc));
          !st)
        return fail(st.message());
      ++r.batches;
      r.frames += b.frames.size();
      streams[next_log].Advance();
    }
    if (!in.status()) return fail(in.status().message());
  } catch (const std::runtime_error& e) {
    (void)w.Close();
    return fail(e.what());
  }
  if (Status st = w.Close(); !st) return fail(st.message());
  std::error_code ec;
  std::filesystem::rename(tmp, mcap_path, ec);
  if (ec) return fail("cannot rename '" + tmp + "': " + ec.message());
  if (result) *result = r;
  return {};
}

}  // namespace hil::record
