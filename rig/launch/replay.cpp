#include "rig/launch/replay.hpp"

#include "rig/launch/format.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <dds/dds.h>
#include "interfaces/can/bus.hpp"
#include "interfaces/can/candump_log.hpp"

#include "can_frames.h"
#include "interfaces/dds/cdr.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/security.hpp"
#include "interfaces/time/clock.hpp"
#include "rig/record/mcap_reader.hpp"
#include "rig/record/topic_recorder.hpp"

namespace hil::rig {
namespace {

using time::Nanoseconds;
using namespace std::chrono_literals;

std::atomic<int> g_replay_signal{0};
extern "C" void OnReplaySignal(int s) { g_replay_signal.store(s); }

void InstallReplaySignals() {
  struct sigaction sa {};
  sa.sa_handler = OnReplaySignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

/// A fatal condition: bad input (2) or a failure of DDS or CAN (1).
struct ReplayError : std::runtime_error {
  ReplayError(const std::string& m, int code) : std::runtime_error(m), exit_code(code) {}
  int exit_code;
};
[[noreturn]] void BadInput(const std::string& m) { throw ReplayError(m, 2); }

// --- the rig's recorded topics ------------------------------------------------------------------

/// One topic's writer, whatever its type.
class TopicOut {
 public:
  virtual ~TopicOut() = default;
  /// Decodes a recorded message (its CDR) and writes the sample as recorded: seq, sample and
  /// publish times and every field unchanged, so that the wire carries the recorded bytes.
  /// Throws std::invalid_argument if the bytes are not a sample of the topic's type.
  virtual void Publish(std::span<const std::byte> cdr) = 0;
  virtual std::uint32_t MatchedReaders() const = 0;
  virtual bool WaitForReaders(std::chrono::nanoseconds timeout) = 0;
  virtual dds_entity_t writer() const = 0;
};

template <typename T>
class TypedOut final : public TopicOut {
 public:
  // The writer's QoS is dds::Writer's default for the topic's kind: what the nodes use.
  explicit TypedOut(const dds::Participant& p) : topic_(p), writer_(p, topic_) {}
  void Publish(std::span<const std::byte> cdr) override {
    std::string why;
    if (!dds::ReadCdr(cdr, sample_, &why)) throw std::invalid_argument(why);
    writer_.Write(sample_);
  }
  std::uint32_t MatchedReaders() const override { return writer_.MatchedReaders(); }
  bool WaitForReaders(std::chrono::nanoseconds timeout) override { return writer_.WaitForReaders(1, timeout); }
  dds_entity_t writer() const override { return writer_.get(); }

 private:
  dds::Topic<T> topic_;
  dds::Writer<T> writer_;
  T sample_{};
};

struct TopicEntry {
  const char* name;
  std::unique_ptr<TopicOut> (*make)(const dds::Participant&);
  bool (*check)(std::span<const std::byte>, std::string*);  ///< decodes as the topic's type
};

template <typename T>
TopicEntry Entry() {
  return {dds::TopicTraits<T>::kName,
          [](const dds::Participant& p) -> std::unique_ptr<TopicOut> { return std::make_unique<TypedOut<T>>(p); },
          [](std::span<const std::byte> cdr, std::string* why) {
            T s;
            return dds::ReadCdr(cdr, s, why);
          }};
}

constexpr std::size_t kTopicCount = 12;
static_assert(kTopicCount == static_cast<std::size_t>(record::RecordedTopic::kCount),
              "replay every topic a recording holds");
/// The topics a recording holds (rig/record/topic_recorder.hpp), in its channel order.
const std::array<TopicEntry, kTopicCount>& Topics() {
  static const std::array<TopicEntry, kTopicCount> t{
      Entry<hil_SensorReadings>(), Entry<hil_GroundTruth>(),    Entry<hil_WinchSpeedInstructions>(),
      Entry<hil_WinchStates>(),    Entry<hil_MissionCommand>(), Entry<hil_MissionAck>(),
      Entry<hil_MissionStatus>(),  Entry<hil_Alarm>(),          Entry<hil_NodeHealth>(),
      Entry<hil_Verdict>(),        Entry<hil_CanBusLoad>(),     Entry<hil_FaultEvent>()};
  return t;
}

std::span<const std::byte> Bytes(const record::McapMessage& m) {
  return std::as_bytes(std::span<const char>(m.data.data(), m.data.size()));
}

int TopicIndex(const std::string& name) {
  for (std::size_t i = 0; i < kTopicCount; ++i)
    if (name == Topics()[i].name) return static_cast<int>(i);
  return -1;
}

std::string TopicList() {
  std::string s;
  for (const TopicEntry& e : Topics()) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

// --- the CAN log --------------------------------------------------------------------------------

/// Frames to send, in the order of their times (error frames skipped: a bus cannot send one).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame; false at the end. Throws bad input for a malformed frame.
  virtual bool Next(can::CanFrame& f) = 0;
  /// Error frames skipped so far.
  std::uint64_t error_frames() const { return error_frames_; }

 protected:
  std::uint64_t error_frames_ = 0;
};

/// The frames of a candump -l log, line by line (blank lines skipped).
class CanLog final : public FrameSource {
 public:
  explicit CanLog(const std::string& path) : path_(path), in_(path) {
    if (!in_) BadInput("--can-log: cannot open '" + path + "': " + std::strerror(errno));
  }
  bool Next(can::CanFrame& f) override {
    while (std::getline(in_, line_)) {
      ++line_no_;
      if (line_.find_first_not_of(" \t\r") == std::string::npos) continue;
      if (!can::ParseCandumpLine(line_, f)) {
        std::string shown = line_.substr(0, 60);
        BadInput("'" + path_ + "' line " + std::to_string(line_no_) + ": '" + shown +
                 (line_.size() > 60 ? "...'" : "'") +
                 " is not a candump -l line; expected e.g. '(1700000000.123456) vcan0 123#DEADBEEF'");
      }
      if (f.error) {
        ++error_frames_;
        continue;
      }
      return true;
    }
    if (in_.bad()) BadInput("'" + path_ + "': read error after line " + std::to_string(line_no_));
    return false;
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::string line_;
  std::uint64_t line_no_ = 0;
};

/// The frames of a recording's CAN channel (hil::CanFrames batches, rig/record/can_channel.hpp),
/// each with its receive time as its time.
class RecordedCan final : public FrameSource {
 public:
  RecordedCan(const std::string& path, std::uint16_t channel) : path_(path), channel_(channel) {
    if (const record::Status st = r_.Open(path); !st) BadInput(st.message());
  }
  ~RecordedCan() override { Free(); }
  RecordedCan(const RecordedCan&) = delete;
  RecordedCan& operator=(const RecordedCan&) = delete;

  bool Next(can::CanFrame& f) override {
    for (;;) {
      while (next_ < batch_.frames._length) {
        const hil_CanFrame& c = batch_.frames._buffer[next_++];
        if (c.error) {
          ++error_frames_;
          continue;
        }
        f = can::CanFrame{};
        f.id = c.extended ? (c.id & can::kEffMask) | can::kEffFlag : (c.id & can::kSffMask);
        if (c.remote) f.id |= can::kRtrFlag;
        f.dlc = c.dlc > 8 ? 8 : c.dlc;
        for (int i = 0; i < f.dlc; ++i) f.data[i] = c.data[i];
        f.stamp_ns = c.receive_time_ns;
        return true;
      }
      record::McapMessage m;
      do {
        if (!r_.Next(m)) {
          if (!r_.status()) BadInput(r_.status().message());
          return false;
        }
      } while (m.channel_id != channel_);
      Free();
      std::string why;
      if (!dds::ReadCdr(Bytes(m), &batch_, &hil_CanFrames_desc, &why))
        BadInput("'" + path_ + "': the CAN batch at byte offset " + std::to_string(m.offset) + " (sequence " +
                 std::to_string(m.sequence) + ") does not decode: " + why);
      decoded_ = true;
      next_ = 0;
    }
  }

 private:
  void Free() {
    if (decoded_) dds_sample_free(&batch_, &hil_CanFrames_desc, DDS_FREE_CONTENTS);
    batch_ = hil_CanFrames{};
    decoded_ = false;
  }
  std::string path_;
  std::uint16_t channel_;
  record::McapReader r_;
  hil_CanFrames batch_{};
  bool decoded_ = false;
  std::uint32_t next_ = 0;
};

// --- the replay ---------------------------------------------------------------------------------

/// A stretch of time with no event of a stream (from, to: events or +-infinity).
struct Gap {
  std::int64_t from, to;
};
/// A longer stretch without an event is a jump of the time base, not a pause (the rig writes
/// its health every second).
constexpr std::int64_t kMaxGapNs = 5'000'000'000;

/// The times of one stream's events: first, last and the gaps longer than kMaxGapNs.
struct Extent {
  bool any = false;
  std::int64_t first = 0, last = 0;
  std::vector<Gap> inner;
  void Add(std::int64_t t) {
    if (!any) first = last = t;
    else if (t - last > kMaxGapNs) inner.push_back({last, t});
    any = true;
    last = std::max(last, t);
  }
  /// Every gap, from -infinity to the first event to +infinity after the last.
  std::vector<Gap> Gaps() const {
    if (!any) return {{INT64_MIN, INT64_MAX}};
    std::vector<Gap> g{{INT64_MIN, first}};
    g.insert(g.end(), inner.begin(), inner.end());
    g.push_back({last, INT64_MAX});
    return g;
  }
};

struct TopicState {
  bool selected = false;
  std::uint64_t in_file = 0, sent = 0;
  std::unique_ptr<TopicOut> out;
};

class Replay {
 public:
  explicit Replay(const ReplayArgs& a) : a_(a), tty_(::isatty(STDOUT_FILENO) != 0) {}

  int Execute() {
    CheckArguments();
    ScanRecording();
    if (!a_.can_uri.empty()) ScanCanLog();
    TimeBase();
    OpenOutputs();
    Announce();
    WaitForReaders();
    if (!Interrupted()) Play();
    if (!Interrupted()) WaitForAcks();
    Progress(true);
    return Summary();
  }

 private:
  bool Interrupted() const { return g_replay_signal.load() != 0; }

  void CheckArguments() {
    if (!(a_.speed >= 0.1 && a_.speed <= 1000.0))
      BadInput("--speed: value '" + FormatG(a_.speed) + "' is out of range; expected a speed factor in [0.1, 1000]");
    if (!(a_.wait_readers_s >= 0.0 && a_.wait_readers_s <= 60.0))
      BadInput("--wait-readers: value '" + FormatG(a_.wait_readers_s) + "' is out of range; expected 0..60 s");
    if (!a_.can_log.empty() && a_.can_uri.empty())
      BadInput("--can-log: '" + a_.can_log + "' needs --can URI (where to send its frames)");
    if (!a_.dds_security.empty()) {
      try {
        dds::CheckSecurityFiles(
            dds::FilesOf(a_.dds_security, "replay"),
            std::chrono::system_clock::time_point(
                std::chrono::duration_cast<std::chrono::system_clock::duration>(time::WallClock{}.Now())));
      } catch (const std::invalid_argument& e) {
        BadInput(std::string("--dds-security: ") + e.what());
      }
    }
    try {
      dds_config_ = dds::DdsConfig{a_.domain, a_.dds_profile, a_.dds_security, a_.dds_security.empty() ? "" : "replay"};
      (void)dds::ProfileXml(dds_config_);  // validates, and reads a profile file
    } catch (const std::invalid_argument& e) {
      std::string m = e.what();
      for (const auto& [key, flag] :
           {std::pair<std::string, std::string>{"dds.profile", "--dds-profile"}, {"dds.domain_id", "--domain"}})
        if (m.rfind(key, 0) == 0) m = flag + m.substr(key.size());
      BadInput(m);
    }
    if (a_.topics.empty()) {
      for (TopicState& t : topics_) t.selected = true;
    } else {
      for (const std::string& name : a_.topics) {
        const int i = TopicIndex(name);
        if (i < 0)
          BadInput("--topics: '" + name +
                   "' is not a recorded rig topic; expected a comma-separated list of: " + TopicList());
        topics_[static_cast<std::size_t>(i)].selected = true;
      }
    }
  }

  /// Which topic a channel's messages go to (-1: not replayed), decided at its first message.
  int ChannelTopic(const record::McapReader& r, std::uint16_t id) {
    const auto it = channel_topic_.find(id);
    if (it != channel_topic_.end()) return it->second;
    const record::McapChannel& ch = r.channels().at(id);
    int t = TopicIndex(ch.topic);
    if (IsCanChannel(r, ch)) {
      if (can_channel_ == 0) can_channel_ = id;  // the first: its frames go to --can
      t = -1;
    } else if (t < 0) {
      std::printf("note: channel %u ('%s') is not one of the recorded rig topics: not replayed\n", ch.id,
                  ch.topic.c_str());
    } else if (!topics_[static_cast<std::size_t>(t)].selected) {
      t = -1;
    } else if (ch.message_encoding != "cdr") {
      BadInput("'" + a_.file + "': channel " + std::to_string(ch.id) + " ('" + ch.topic + "') has message encoding '" +
               ch.message_encoding + "'; expected cdr (as hil-monitor --record writes)");
    }
    channel_topic_[id] = t;
    return t;
  }

  /// Reads the whole recording once: every message must decode (nothing is sent from a file
  /// that would fail half-way); counts per topic and the log-time range.
  void ScanRecording() {
    record::McapReader r;
    if (const record::Status st = r.Open(a_.file); !st) BadInput(st.message());
    record::McapMessage m;
    while (!Interrupted() && r.Next(m)) {
      const int t = ChannelTopic(r, m.channel_id);
      if (t < 0) continue;
      if (std::string why; !Topics()[static_cast<std::size_t>(t)].check(Bytes(m), &why))
        BadInput("'" + a_.file + "': the message at byte offset " + std::to_string(m.offset) + " (" +
                 Topics()[static_cast<std::size_t>(t)].name + ", sequence " + std::to_string(m.sequence) +
                 ") does not decode: " + why);
      ++topics_[static_cast<std::size_t>(t)].in_file;
      mcap_.Add(LogTime(m));
      ++messages_in_file_;
    }
    if (!r.status()) BadInput(r.status().message());
    library_ = r.library();
    if (r.truncated()) {
      truncated_ = true;
      std::fprintf(stderr,
                   "hil-rig: warning: '%s' was cut short at byte %llu of %llu (its writer was killed?): replaying "
                   "the %llu messages before the cut\n",
                   a_.file.c_str(), static_cast<unsigned long long>(r.offset()),
                   static_cast<unsigned long long>(r.size()), static_cast<unsigned long long>(messages_in_file_));
    }
  }

  static bool IsCanChannel(const record::McapReader& r, const record::McapChannel& ch) {
    const auto s = r.schemas().find(ch.schema_id);
    return ch.topic.rfind("can/", 0) == 0 && ch.message_encoding == "cdr" && s != r.schemas().end() &&
           s->second.name == "hil::CanFrames";
  }

  /// Where the frames come from: --can-log, or the recording's CAN channel.
  std::unique_ptr<FrameSource> Frames() const {
    if (!a_.can_log.empty()) return std::make_unique<CanLog>(a_.can_log);
    return std::make_unique<RecordedCan>(a_.file, can_channel_);
  }
  std::string FramesName() const {
    return a_.can_log.empty() ? "the recording's can/ channel" : "'" + a_.can_log + "'";
  }

  void ScanCanLog() {
    if (a_.can_log.empty() && can_channel_ == 0)
      BadInput("--can: '" + a_.file +
               "' has no CAN channel (can/<bus>, hil::CanFrames); give --can-log FILE for the frames to send");
    const std::unique_ptr<FrameSource> log = Frames();
    can::CanFrame f;
    while (!Interrupted() && log->Next(f)) {
      can_.Add(f.stamp_ns);
      ++frames_in_file_;
    }
    can_error_frames_ = log->error_frames();
  }

  /// The time line: t0 = the first time of either stream; a stretch of more than kMaxGapNs
  /// without a message or a frame is played as no time at all (a jump of the time base: in real
  /// time hil-monitor's first health sample is stamped 0, the rest CLOCK_MONOTONIC). A CAN log
  /// that does not overlap the recording is on another clock: bad input.
  void TimeBase() {
    constexpr double kSlack = 10e9;  // 10 s; in double: a stamp may be anywhere in int64
    const auto d = [](std::int64_t t) { return static_cast<double>(t); };
    if (mcap_.any && can_.any && (d(can_.first) > d(mcap_.last) + kSlack || d(can_.last) + kSlack < d(mcap_.first)))
      BadInput("--can-log: the times of '" + a_.can_log + "' (" + FormatG(can_.first * 1e-9) + ".." +
               FormatG(can_.last * 1e-9) + " s) do not overlap those of '" + a_.file + "' (" +
               FormatG(mcap_.first * 1e-9) + ".." + FormatG(mcap_.last * 1e-9) +
               " s); expected a log on the recording's time base (e.g. the can.log of the same run)");
    if (!mcap_.any && !can_.any) return;
    t0_ = !can_.any ? mcap_.first : !mcap_.any ? can_.first : std::min(mcap_.first, can_.first);
    const std::int64_t last = !can_.any ? mcap_.last : !mcap_.any ? can_.last : std::max(mcap_.last, can_.last);
    // A stretch without events of both streams: the intersection of their gaps.
    const std::vector<Gap> a = mcap_.Gaps(), b = can_.Gaps();
    for (std::size_t i = 0, j = 0; i < a.size() && j < b.size();) {
      const std::int64_t lo = std::max(a[i].from, b[j].from), hi = std::min(a[i].to, b[j].to);
      if (lo > INT64_MIN && hi < INT64_MAX && hi - lo > kMaxGapNs) jumps_.push_back({lo, hi});
      if (a[i].to < b[j].to) ++i;
      else ++j;
    }
    for (std::size_t k = 0; k < jumps_.size() && k < 5; ++k)
      std::printf(
          "note: no message for %.1f s after log time %.1f s (a jump of the time base?): played without the gap\n",
          (jumps_[k].to - jumps_[k].from) * 1e-9, (jumps_[k].from - t0_) * 1e-9);
    span_ = Effective(last);
  }

  /// Time since t0 on the played time line (the jumps cut out).
  std::int64_t Effective(std::int64_t t) const {
    std::int64_t e = t - t0_;
    for (const Gap& g : jumps_) {
      if (t >= g.to) e -= g.to - g.from;
      else if (t > g.from) e -= t - g.from;
    }
    return std::max<std::int64_t>(e, 0);
  }

  static std::int64_t LogTime(const record::McapMessage& m) {
    return static_cast<std::int64_t>(std::min<std::uint64_t>(m.log_time_ns, INT64_MAX));
  }

  void OpenOutputs() {
    if (messages_in_file_ > 0) {
      try {
        part_.emplace(dds_config_);
        for (std::size_t i = 0; i < kTopicCount; ++i)
          if (topics_[i].in_file > 0) topics_[i].out = Topics()[i].make(*part_);
      } catch (const std::invalid_argument& e) {
        BadInput(std::string("--dds-profile: ") + e.what());
      } catch (const std::exception& e) {
        throw ReplayError(std::string("DDS: ") + e.what(), 1);
      }
    }
    if (!a_.can_uri.empty()) {
      can::OpenResult r = can::OpenBus(a_.can_uri);
      if (!r.bus) BadInput("--can: " + r.error);
      bus_ = std::move(r.bus);
    }
  }

  void Announce() {
    std::size_t n_topics = 0;
    for (const TopicState& t : topics_) n_topics += t.in_file > 0;
    std::printf(
        "replaying '%s' (written by %s%s): %llu messages on %zu topics over %.1f s, at %sx onto DDS domain %d (%s)\n",
        a_.file.c_str(), library_.empty() ? "an unnamed library" : library_.c_str(), truncated_ ? ", cut short" : "",
        static_cast<unsigned long long>(messages_in_file_), n_topics, span_ * 1e-9, FormatG(a_.speed).c_str(),
        a_.domain, a_.dds_profile.c_str());
    if (!a_.can_uri.empty())
      std::printf(
          "  and %llu CAN frames of %s on %s%s\n", static_cast<unsigned long long>(frames_in_file_),
          FramesName().c_str(), a_.can_uri.c_str(),
          can_error_frames_ ? (" (" + std::to_string(can_error_frames_) + " error frames not sent)").c_str() : "");
    for (const std::string& name : a_.topics)
      if (topics_[static_cast<std::size_t>(TopicIndex(name))].in_file == 0)
        std::printf("note: %s is not in the recording\n", name.c_str());
    std::fflush(stdout);
  }

  /// Discovery is asynchronous: a volatile or best-effort reader never gets what was written
  /// before it matched. Waits until every writer has a reader, or wait_readers_s.
  void WaitForReaders() {
    if (!part_ || a_.wait_readers_s <= 0.0) return;
    const Nanoseconds deadline = clock_.Now() + Nanoseconds(std::llround(a_.wait_readers_s * 1e9));
    for (;;) {
      bool all = true;
      for (TopicState& t : topics_) {
        if (!t.out || t.out->MatchedReaders() > 0) continue;
        all = false;
        const Nanoseconds left = deadline - clock_.Now();
        if (left <= Nanoseconds{0} || Interrupted()) break;
        t.out->WaitForReaders(std::min<Nanoseconds>(left, 100ms));  // blocks on the DDS status
      }
      if (all) return;
      if (clock_.Now() >= deadline || Interrupted()) break;
    }
    std::string missing;
    for (std::size_t i = 0; i < kTopicCount; ++i)
      if (topics_[i].out && topics_[i].out->MatchedReaders() == 0)
        missing += (missing.empty() ? "" : ", ") + std::string(Topics()[i].name);
    if (!missing.empty() && !Interrupted())
      std::printf("no reader after %s s of: %s (starting anyway)\n", FormatG(a_.wait_readers_s).c_str(),
                  missing.c_str());
    std::fflush(stdout);
  }

  /// Blocks until `deadline` on the clock; false if a signal came first. Sleeps in slices of at
  /// most 100 ms (absolute deadlines) so that a signal and the progress line are seen.
  bool WaitUntil(Nanoseconds deadline) {
    for (;;) {
      if (Interrupted()) return false;
      const Nanoseconds now = clock_.Now();
      if (now >= deadline) return true;
      Progress(false);
      clock_.SleepUntil(std::min<Nanoseconds>(deadline, now + 100ms));
    }
  }

  bool NextMessage(record::McapReader& r, record::McapMessage& m, int& topic) {
    while (r.Next(m)) {
      topic = ChannelTopic(r, m.channel_id);
      if (topic >= 0) return true;
    }
    if (!r.status()) BadInput(r.status().message());  // the file changed since the scan
    return false;
  }

  void Play() {
    record::McapReader r;
    if (const record::Status st = r.Open(a_.file); !st) BadInput(st.message());
    std::unique_ptr<FrameSource> log;
    if (bus_) log = Frames();
    record::McapMessage m;
    can::CanFrame f;
    int topic = -1;
    bool have_m = messages_in_file_ > 0 && NextMessage(r, m, topic);
    bool have_f = log && log->Next(f);
    start_ = clock_.Now();
    started_ = true;
    while (have_m || have_f) {
      const std::int64_t tm = have_m ? LogTime(m) : 0;
      const std::int64_t tf = have_f ? f.stamp_ns : 0;
      const bool take_m = have_m && (!have_f || tm <= tf);
      const std::int64_t t = Effective(take_m ? tm : tf);
      // Absolute deadlines from the start: a late message does not delay the later ones.
      const double after_ns = std::min(static_cast<double>(t) / a_.speed, 4e18);  // (about 127 years)
      if (!WaitUntil(start_ + Nanoseconds(std::llround(after_ns)))) return;
      if (take_m) {
        TopicState& ts = topics_[static_cast<std::size_t>(topic)];
        try {
          ts.out->Publish(Bytes(m));
        } catch (const dds::DdsError& e) {
          throw ReplayError(std::string(Topics()[static_cast<std::size_t>(topic)].name) + ": " + e.what(), 1);
        } catch (const std::exception& e) {  // the file changed since the scan
          BadInput("'" + a_.file + "': the message at byte offset " + std::to_string(m.offset) +
                   " does not decode: " + e.what());
        }
        ++ts.sent;
        ++messages_sent_;
        have_m = NextMessage(r, m, topic);
      } else {
        switch (bus_->Send(f)) {
          case can::SendResult::kOk:
            ++frames_sent_;
            break;
          case can::SendResult::kDropped:
            ++frames_dropped_;
            break;
          case can::SendResult::kError:
            ++frames_failed_;
            break;
        }
        have_f = log->Next(f);
      }
      log_time_ = t;
      Progress(false);
    }
    finished_ = true;
  }

  /// Every writer is reliable: let the reliable readers acknowledge what was written last.
  void WaitForAcks() {
    const Nanoseconds deadline = clock_.Now() + 2s;
    for (TopicState& t : topics_) {
      if (!t.out) continue;
      const Nanoseconds left = deadline - clock_.Now();
      if (left <= Nanoseconds{0}) break;
      (void)dds_wait_for_acks(t.out->writer(), dds::Timeout(left));
    }
  }

  void Progress(bool final) {
    if (!a_.progress) return;
    const bool tty = tty_;
    if (final && !tty) return;  // the summary follows
    const Nanoseconds now = clock_.Now();
    if (!final && now - last_progress_ < (tty ? Nanoseconds(250ms) : Nanoseconds(10s))) return;
    if (!final && !tty && !started_) return;
    last_progress_ = now;
    const double span = static_cast<double>(span_);
    const double done = span > 0 ? static_cast<double>(log_time_) / span : (finished_ ? 1.0 : 0.0);
    char line[256];
    std::snprintf(line, sizeof line, "log time %7.1f / %.1f s | %llu messages, %llu CAN frames sent | %3.0f %% done",
                  log_time_ * 1e-9, span * 1e-9, static_cast<unsigned long long>(messages_sent_),
                  static_cast<unsigned long long>(frames_sent_), 100.0 * std::clamp(done, 0.0, 1.0));
    if (tty) std::printf("\r\033[K%s%s", line, final ? "\n" : "");
    else std::printf("%s\n", line);
    std::fflush(stdout);
  }

  int Summary() {
    const int sig = g_replay_signal.load();
    const double wall_s = started_ ? time::ToSeconds(clock_.Now() - start_) : 0.0;
    if (sig)
      std::fprintf(stderr, "hil-rig: replay interrupted by signal %d at log time %.1f s\n", sig, log_time_ * 1e-9);
    std::printf("replayed %llu of %llu messages%s in %.1f s (%s x the recorded pace):\n",
                static_cast<unsigned long long>(messages_sent_), static_cast<unsigned long long>(messages_in_file_),
                truncated_ ? " (the file was cut short)" : "", wall_s, FormatG(a_.speed).c_str());
    for (std::size_t i = 0; i < kTopicCount; ++i)
      if (topics_[i].in_file > 0)
        std::printf("  %-30s %8llu / %llu\n", Topics()[i].name, static_cast<unsigned long long>(topics_[i].sent),
                    static_cast<unsigned long long>(topics_[i].in_file));
    if (bus_)
      std::printf("  %-30s %8llu / %llu (%llu dropped, %llu failed)\n", ("CAN " + a_.can_uri).c_str(),
                  static_cast<unsigned long long>(frames_sent_), static_cast<unsigned long long>(frames_in_file_),
                  static_cast<unsigned long long>(frames_dropped_), static_cast<unsigned long long>(frames_failed_));
    std::fflush(stdout);
    if (sig) return 128 + sig;
    if (frames_failed_ + frames_dropped_ > 0) {
      std::fprintf(stderr, "hil-rig: replay: %llu CAN frames could not be sent on %s (%llu dropped, %llu failed)\n",
                   static_cast<unsigned long long>(frames_failed_ + frames_dropped_), a_.can_uri.c_str(),
                   static_cast<unsigned long long>(frames_dropped_), static_cast<unsigned long long>(frames_failed_));
      return 1;
    }
    return 0;
  }

  ReplayArgs a_;
  dds::DdsConfig dds_config_;
  std::optional<dds::Participant> part_;  // before topics_: their writers are deleted first
  std::array<TopicState, kTopicCount> topics_{};
  std::map<std::uint16_t, int> channel_topic_;
  std::string library_;
  bool tty_ = false;  ///< stdout is a terminal: the progress line is redrawn in place
  bool truncated_ = false, started_ = false, finished_ = false;
  std::uint64_t messages_in_file_ = 0, messages_sent_ = 0;
  std::uint64_t frames_in_file_ = 0, frames_sent_ = 0, frames_dropped_ = 0, frames_failed_ = 0, can_error_frames_ = 0;
  Extent mcap_, can_;
  std::vector<Gap> jumps_;                         ///< cut out of the time line
  std::int64_t t0_ = 0, span_ = 0, log_time_ = 0;  ///< log_time_, span_: since t0, on the time line
  time::MonotonicClock clock_;
  Nanoseconds start_{0}, last_progress_{0};
  std::unique_ptr<can::CanBus> bus_;
  std::uint16_t can_channel_ = 0;  ///< the recording's CAN channel (0: none)
};

}  // namespace

int RunReplayCommand(const ReplayArgs& a) {
  InstallReplaySignals();
  try {
    Replay r(a);
    return r.Execute();
  } catch (const ReplayError& e) {
    std::fprintf(stderr, "hil-rig: replay: %s\n", e.what());
    return e.exit_code;
  }
}

}  // namespace hil::rig
